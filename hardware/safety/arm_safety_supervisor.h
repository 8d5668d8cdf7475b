#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "hardware/safety/safety_fault.h"
#include "hardware/safety/safety_limits.h"
#include "hardware/safety/safety_sample.h"
#include "hardware/safety/safety_supervisor.h"
#include "hardware/safety/workspace_limits.h"

namespace forcesync::hardware::safety {

/// Everything an arm's supervisor checks in one tick, gathered by the rig after the tick's
/// measurements and the controller's commands are known and before any command is sent. SI
/// units, the arm's base frame.
struct ArmSafetySample {
  long tick = 0;
  double time_s = 0.0;  ///< [s] from the start of the run
  /// One per joint, in the supervisor's joint order: the joint's measurements, its drive's health
  /// and its command. Their sensor, interaction and deadline fields are not read (the arm's own,
  /// below, are: one sensor at the hand, one loop).
  std::span<const SafetySample> joints;
  double hand_x_m = 0.0, hand_y_m = 0.0;        ///< the forward kinematics of the angles
  double hand_vx_m_s = 0.0, hand_vy_m_s = 0.0;  ///< J(q) q̇
  double contact_force_n = 0.0;                 ///< |F| at the hand, tared
  double sensor_age_s = 0.0;                    ///< age of the newest force/torque record
  SensorCondition sensor_condition = SensorCondition::kOk;
  std::uint32_t sensor_status = 0;
  long consecutive_deadline_misses = 0;
};

/// A joint's limits as its supervisor checks them inside an arm's: the interaction, the sensor and
/// the deadlines are the arm's (the joint's sample carries neutral values there), so their limits
/// are set to values those neutral samples pass, and only the joint's own limits can be wrong.
SafetyLimits ArmJointLimits(SafetyLimits limits);

/// The safety supervisor of an arm driven in real time: one SafetySupervisor per joint (its
/// drive's health, its angle with the braking distance, velocity, current, its command's limits
/// and rate; SafetySupervisor's checks 1, 2, 4 and 6) and the arm's own checks, in this order (the
/// first breach is the cause):
///   1. the hand's values finite;
///   2. each joint in order (the joint's SafetySupervisor::Check on its sample, its sensor and
///      interaction fields neutral);
///   3. the sensor at the hand: its status, a record older than sensor_age;
///   4. the workspace: the hand outside [x_min, x_max] × [y_min, y_max], or where it would be
///      after one more tick plus the sensor's age at its present speed (the quick stop reaches
///      the drives a tick later; the joints' own braking distances bound the rest);
///   5. |F| at the hand above contact_force (ISO/TS 15066, hands and fingers, by default);
///   6. consecutive_deadline_misses ≥ deadline_misses.
/// A breach of any joint or of the arm latches one fault for the whole arm — the rig quick-stops
/// every joint in that tick — with the joint that breached (fault_joint(), its node id), or −1
/// where the cause is the arm's (the hand, the sensor, the loop). Trip() latches a cause found
/// elsewhere (a node's EMCY or heartbeat seen by the master, a failed tick). Reset() clears every
/// latch: a restart is an explicit act.
///
/// Parameters: per joint its node id (1–127, distinct), SafetyLimits (Problems() empty; its
/// contact_force, sensor_age and deadline_misses are the workspace's, and its external-torque
/// limit unused — the interaction is checked at the hand) and setpoint kind; the workspace limits
/// (Problems() empty); the tick period T > 0 [s]. State: the latch, each joint's supervisor.
/// Check(), Trip() and Reset() allocate nothing.
class ArmSafetySupervisor {
 public:
  struct Joint {
    int node_id = 0;
    SafetyLimits limits;
    SetpointKind kind = SetpointKind::kCurrent;
  };

  /// std::invalid_argument listing every problem: no joint, a bad or repeated node id, each
  /// joint's limits (named "joint N: limits.…"), the workspace's ("workspace.…"), the period.
  ArmSafetySupervisor(const std::vector<Joint>& joints, const WorkspaceLimits& workspace,
                      double period_s);

  /// Sets joint j's rate-check reference (its drive's hold command at enable).
  void SetReference(int j, double setpoint);
  /// True if every joint's command may be sent. On a breach: latches the fault, returns false.
  /// After a trip: false without checking. `sample.joints` must have one entry per joint
  /// (std::invalid_argument otherwise).
  bool Check(const ArmSafetySample& sample);
  /// Latches `cause` for joint `joint` (−1: the arm's) unless a fault is latched already.
  void Trip(SafetyFaultCause cause, long tick, double time_s, const char* text, int joint = -1,
            double value = 0.0, double limit = 0.0);
  /// Clears every latch and sets each joint's reference (`setpoints`: one per joint).
  void Reset(std::span<const double> setpoints);

  bool tripped() const { return fault_.cause != SafetyFaultCause::kNone; }
  const SafetyFault& fault() const { return fault_; }
  /// The joint whose check latched the fault (its index), or −1 (the arm's cause, or none).
  int fault_joint() const { return fault_joint_; }
  /// Its node id, or 0.
  int fault_node_id() const { return fault_joint_ < 0 ? 0 : node_ids_[fault_joint_]; }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  int node_id(int j) const { return node_ids_.at(j); }
  const SafetySupervisor& joint(int j) const { return joints_.at(j); }
  const WorkspaceLimits& workspace() const { return workspace_; }
  double period() const { return period_; }
  std::uint64_t checks() const { return checks_; }

 private:
  bool Breach(const ArmSafetySample& s, SafetyFaultCause cause, double value, double limit,
              const char* format, ...) __attribute__((format(printf, 6, 7)));

  std::vector<SafetySupervisor> joints_;
  std::vector<int> node_ids_;
  std::vector<SafetySample> scratch_;  ///< each joint's sample with the arm's fields neutral
  WorkspaceLimits workspace_;
  double period_;
  SafetyFault fault_;
  int fault_joint_ = -1;
  std::uint64_t checks_ = 0;
};

}  // namespace forcesync::hardware::safety
