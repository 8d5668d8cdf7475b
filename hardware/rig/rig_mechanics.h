#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hardware/epos2/epos2_config.h"
#include "hardware/epos2/epos2_drive.h"
#include "hardware/netft/netft_calibration.h"
#include "hardware/safety/safety_fault.h"
#include "hardware/safety/safety_limits.h"
#include "hardware/safety/safety_sample.h"
#include "hardware/world/command_gate.h"
#include "hardware/world/joint_torque_sensor.h"
#include "hardware/world/sensor_to_joint_mapping.h"
#include "systems/framework/diagram.h"

namespace forcesync::hardware::rig {

/// What a robot is to its JointRig besides the bus, the drives' start-up and the sensor's stream:
/// its joints (each an EPOS2 with its limits), the meaning of its force/torque sensor, the world
/// diagram behind the controller's boundary, and the safety supervisor that reviews every tick's
/// commands. The rig runs the same phases for every robot; a robot is one of these:
/// JointMechanics (one joint with the sensor at it: the wrist) and ArmMechanics (a planar
/// two-link arm with the sensor at the hand).
///
/// The supervisor's part: Check() gets one SafetySample per joint, in joints()'s order, each with
/// its drive's measurements, health and command and the sensor's tared reading (torque about the
/// sensor mapping's axis, |F|, age, status) and the tick's deadline record; on a breach it
/// latches the fault and returns false, and the rig quick-stops every joint in that tick. Check(),
/// Trip() and SetReference() allocate nothing.
class RigMechanics {
 public:
  /// One joint: its drive (its mode decides the setpoint's unit) and its safety limits.
  struct Joint {
    epos2::Epos2Config drive;
    safety::SafetyLimits limits;
  };

  virtual ~RigMechanics() = default;

  virtual const std::vector<Joint>& joints() const = 0;
  /// How the rig's JointTorqueSensor maps the tared wrench to the torque it reports.
  virtual world::SensorToJointMapping sensor_mapping() const = 0;
  /// The world diagram on the opened drives (one per joint, in order) and the sensor, with
  /// `gate` reviewing each tick's commands; at the controller's `period_s`.
  virtual std::unique_ptr<systems::Diagram> BuildWorld(std::span<epos2::Epos2Drive* const> drives,
                                                       const world::JointTorqueSensor& sensor,
                                                       world::CommandGate& gate,
                                                       double period_s) const = 0;

  /// True if every joint's command may be sent.
  virtual bool Check(std::span<const safety::SafetySample> joints) = 0;
  /// Latches `cause` (found by the rig: a failed tick, a refused frame) for joint `joint` (−1:
  /// the robot's) unless a fault is latched.
  virtual void Trip(safety::SafetyFaultCause cause, long tick, double time_s, const char* text,
                    int joint = -1, double value = 0.0) = 0;
  virtual bool tripped() const = 0;
  virtual const safety::SafetyFault& fault() const = 0;
  /// The node id of the joint whose check latched the fault, 0 for the robot's own causes (the
  /// sensor, the hand, the loop) or none.
  virtual int fault_node_id() const = 0;
  /// Joint j's rate-check reference (its drive's hold command at enable).
  virtual void SetReference(int joint, double setpoint) = 0;

  /// The "limits set" pre-flight item's sentence.
  virtual std::string DescribeLimits() const = 0;

  /// A pre-flight check of the robot as a whole, after each joint's own.
  struct StartCheck {
    std::string name;  ///< the item's name; empty: the robot has no check of its own
    bool ok = true;
    std::string detail;
  };
  /// The check at the joints' measured `angles` and at the controller's `start` angles [rad], one
  /// per joint. Default: none (one joint's limits are the joint's).
  virtual StartCheck CheckStart(std::span<const double> /*angles*/,
                                std::span<const double> /*start*/) const {
    return {};
  }
  /// The tare bias as the controller would see it at the joints' angles `q` [rad], a clause for
  /// the tare's item; `*at_controller` gets its value [N m or N].
  virtual std::string DescribeTareBias(const netft::NetFtWrench& bias, std::span<const double> q,
                                       double* at_controller) const = 0;
};

/// The supervisor's kind of setpoint for a drive in `mode`.
safety::SetpointKind SetpointKindOf(epos2::Epos2Mode mode);

}  // namespace forcesync::hardware::rig
