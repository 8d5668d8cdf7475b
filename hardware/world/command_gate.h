#pragma once

#include <span>

namespace forcesync::hardware::world {

/// What the joint blocks do with this tick's commands: one decision for every joint of the
/// robot, so that no joint moves on a command its neighbour's check refused.
struct CommandDecision {
  enum class Action {
    kSend,       ///< send every joint's setpoint as reviewed
    kQuickStop,  ///< send every drive's quick stop instead (the gate latched a fault)
    kNone,       ///< send nothing (the drives are already stopping)
  };
  Action action = Action::kSend;
};

/// Reviews the commands of every tick in the joint block's publish, just before they go to the
/// drives: the place where the safety supervisor stands between the controller and the motors
/// (the rig implements it). A block drives one joint (the wrist) or all of a robot's joints (the
/// arm) and hands the gate every command of the tick at once. Review() must not block or
/// allocate; Sent() reports what happened.
class CommandGate {
 public:
  virtual ~CommandGate() = default;
  /// `time_s`: the tick's time [s] from the start of the run; `setpoints`: the controller's
  /// command of each joint in its drive's unit (rad, rad/s or A), in the rig's joint order.
  virtual CommandDecision Review(double time_s, std::span<const double> setpoints) = 0;
  /// After the block acted on the decision: `accepted` false if a drive class refused its value
  /// or the bus refused a frame.
  virtual void Sent(const CommandDecision& decision, std::span<const double> setpoints,
                    bool accepted) = 0;
};

}  // namespace forcesync::hardware::world
