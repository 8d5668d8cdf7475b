#pragma once

#include "hardware/rig/rig_mechanics.h"
#include "hardware/safety/safety_supervisor.h"

namespace forcesync::hardware::rig {

/// One joint with the force/torque sensor at it (the paper's wrist): the EPOS2 joint and the
/// sensor's torque about the joint axis as the world of the wrist's controller
/// (world::BuildHardwareJointWorld: "joint", "torque_sensor"), supervised by one
/// safety::SafetySupervisor, which checks the interaction (|τ| about the joint, |F|) at the joint
/// itself. Parameters: the drive, the safety limits (Problems() empty), the sensor's mapping to the
/// joint axis (Problems() empty), the tick period > 0 [s]; std::invalid_argument otherwise.
class JointMechanics final : public RigMechanics {
 public:
  JointMechanics(const epos2::Epos2Config& drive, const safety::SafetyLimits& limits,
                 const world::SensorToJointMapping& mapping, double period_s);

  const std::vector<Joint>& joints() const override { return joints_; }
  world::SensorToJointMapping sensor_mapping() const override { return mapping_; }
  std::unique_ptr<systems::Diagram> BuildWorld(std::span<epos2::Epos2Drive* const> drives,
                                               const world::JointTorqueSensor& sensor,
                                               world::CommandGate& gate,
                                               double period_s) const override;
  bool Check(std::span<const safety::SafetySample> joints) override;
  void Trip(safety::SafetyFaultCause cause, long tick, double time_s, const char* text,
            int joint = -1, double value = 0.0) override;
  bool tripped() const override { return supervisor_.tripped(); }
  const safety::SafetyFault& fault() const override { return supervisor_.fault(); }
  int fault_node_id() const override;
  void SetReference(int, double setpoint) override { supervisor_.SetReference(setpoint); }
  std::string DescribeLimits() const override;
  std::string DescribeTareBias(const netft::NetFtWrench& bias, std::span<const double> q,
                               double* at_controller) const override;

  const safety::SafetySupervisor& supervisor() const { return supervisor_; }

 private:
  std::vector<Joint> joints_;
  world::SensorToJointMapping mapping_;
  safety::SafetySupervisor supervisor_;
};

}  // namespace forcesync::hardware::rig
