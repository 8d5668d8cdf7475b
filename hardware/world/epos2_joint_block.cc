#include "hardware/world/epos2_joint_block.h"

#include <Eigen/Core>

#include "systems/framework/framework_error.h"

namespace forcesync::hardware::world {

using systems::Context;
using systems::Feedthrough;

Epos2JointBlock::Epos2JointBlock(std::string name, epos2::Epos2Drive& drive, CommandGate& gate,
                                 double period)
    : LeafSystem(std::move(name)), drive_(drive), gate_(gate) {
  systems::CheckPositive("Epos2JointBlock '" + this->name() + "': period [s]", period);
  setpoint_ = DeclareInputPort<double>("drive_setpoint");
  Eigen::VectorXd initial = Eigen::VectorXd::Zero(4);
  initial[3] = static_cast<double>(epos2::Cia402State::kUnknown);
  DeclareCache(initial);
  DeclarePeriodicDiscreteUpdate(period, 0.0, &Epos2JointBlock::Latch, Feedthrough::None());
  DeclarePeriodicPublish(period, 0.0, &Epos2JointBlock::Publish);
  const auto held = Feedthrough::None().TimeInvariant();
  angle_ = DeclareOutputPort<double>("angle", &Epos2JointBlock::CalcAngle, held);
  velocity_ = DeclareOutputPort<double>("angular_velocity", &Epos2JointBlock::CalcVelocity, held);
  current_ = DeclareOutputPort<double>("motor_current", &Epos2JointBlock::CalcCurrent, held);
  state_ = DeclareOutputPort<double>("drive_state", &Epos2JointBlock::CalcState, held);
}

void Epos2JointBlock::Latch(const Context& c, std::span<double>) const {
  const epos2::Epos2Feedback& f = drive_.feedback();
  std::span<double> held = mutable_cache(c);
  held[0] = f.position_rad;
  held[1] = f.velocity_rad_s;
  held[2] = f.current_a;
  held[3] = static_cast<double>(f.state);
}

void Epos2JointBlock::Publish(const Context& c) const {
  const double setpoint[1] = {EvalInput(c, setpoint_)};
  const CommandDecision decision = gate_.Review(c.time(), setpoint);
  bool accepted = true;
  switch (decision.action) {
    case CommandDecision::Action::kSend:
      accepted = drive_.config().mode == epos2::Epos2Mode::kCurrent
                     ? drive_.SendCurrentSetpoint(setpoint[0])
                     : drive_.SendSetpoint(setpoint[0]);
      break;
    case CommandDecision::Action::kQuickStop:
      drive_.RequestQuickStop(epos2::Epos2Drive::Clock::now());
      break;
    case CommandDecision::Action::kNone:
      break;
  }
  gate_.Sent(decision, setpoint, accepted);
}

}  // namespace forcesync::hardware::world
