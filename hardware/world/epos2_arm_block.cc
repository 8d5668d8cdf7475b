#include "hardware/world/epos2_arm_block.h"

#include <stdexcept>

#include "systems/framework/framework_error.h"

namespace forcesync::hardware::world {

using systems::Context;
using systems::Feedthrough;

namespace {

bool CurrentMode(const std::array<epos2::Epos2Drive*, 2>& drives, const std::string& name) {
  for (epos2::Epos2Drive* d : drives)
    if (d == nullptr) throw std::invalid_argument("Epos2ArmBlock '" + name + "': a drive is null");
  const epos2::Epos2Mode m = drives[0]->config().mode;
  auto position = [](epos2::Epos2Mode x) {
    return x == epos2::Epos2Mode::kPosition || x == epos2::Epos2Mode::kProfilePosition;
  };
  const bool current = m == epos2::Epos2Mode::kCurrent;
  if (!current && !position(m))
    throw std::invalid_argument("Epos2ArmBlock '" + name +
                                "': the drives' mode must be current or position (the arm's "
                                "controller gives joint torques or joint angles, no velocities)");
  if (drives[1]->config().mode != m && !(position(m) && position(drives[1]->config().mode)))
    throw std::invalid_argument("Epos2ArmBlock '" + name + "': both drives must be in one mode");
  return current;
}

const TwoLinkKinematics& Kinematics(const TwoLinkKinematics& geometry, const std::string& name) {
  std::vector<std::string> problems = Problems(geometry, "arm.");
  if (!problems.empty()) {
    std::string text = "Epos2ArmBlock '" + name + "':";
    for (const std::string& p : problems) text += "\n  " + p;
    throw std::invalid_argument(text);
  }
  return geometry;
}

template <class Range>
void Within(const Range& problems, const std::string& what) {
  if (problems.empty()) return;
  std::string text = what + ":";
  for (const std::string& p : problems) text += "\n  " + p;
  throw std::invalid_argument(text);
}

}  // namespace

Epos2ArmBlock::Epos2ArmBlock(std::string name, std::array<epos2::Epos2Drive*, 2> drives,
                             const std::array<JointDriveTrain, 2>& trains,
                             const TwoLinkKinematics& geometry, CommandGate& gate, double period)
    : LeafSystem(std::move(name)),
      drives_(drives),
      trains_(trains),
      arm_(Kinematics(geometry, this->name())),
      gate_(gate),
      current_mode_(CurrentMode(drives, this->name())) {
  systems::CheckPositive("Epos2ArmBlock '" + this->name() + "': period [s]", period);
  for (int j = 0; j < 2; ++j)
    Within(Problems(trains[j], "joint" + std::to_string(j + 1) + "."),
           "Epos2ArmBlock '" + this->name() + "'");
  command_ = DeclareInputPort<Eigen::Vector2d>(current_mode_ ? "joint_torque" : "q_d");
  Eigen::VectorXd initial = Eigen::VectorXd::Zero(12);
  initial[10] = initial[11] = static_cast<double>(epos2::Cia402State::kUnknown);
  DeclareCache(initial);
  DeclarePeriodicDiscreteUpdate(period, 0.0, &Epos2ArmBlock::Latch, Feedthrough::None());
  DeclarePeriodicPublish(period, 0.0, &Epos2ArmBlock::Publish);
  const auto held = Feedthrough::None().TimeInvariant();
  state_ = DeclareOutputPort<Eigen::Vector4d>(
      "joint_state",
      [this](const Context& c, Eigen::Vector4d* y) {
        const std::span<const double> h = cache(c);
        *y << h[0], h[1], h[2], h[3];
      },
      held);
  tip_ = DeclareOutputPort<Eigen::Vector2d>(
      "tip_position",
      [this](const Context& c, Eigen::Vector2d* y) {
        *y = Eigen::Vector2d(cache(c)[4], cache(c)[5]);
      },
      held);
  tip_v_ = DeclareOutputPort<Eigen::Vector2d>(
      "tip_velocity",
      [this](const Context& c, Eigen::Vector2d* y) {
        *y = Eigen::Vector2d(cache(c)[6], cache(c)[7]);
      },
      held);
  current_ = DeclareOutputPort<Eigen::Vector2d>(
      "motor_current",
      [this](const Context& c, Eigen::Vector2d* y) {
        *y = Eigen::Vector2d(cache(c)[8], cache(c)[9]);
      },
      held);
  drive_ = DeclareOutputPort<Eigen::Vector2d>(
      "drive_state",
      [this](const Context& c, Eigen::Vector2d* y) {
        *y = Eigen::Vector2d(cache(c)[10], cache(c)[11]);
      },
      held);
}

void Epos2ArmBlock::Latch(const Context& c, std::span<double>) const {
  const epos2::Epos2Feedback& a = drives_[0]->feedback();
  const epos2::Epos2Feedback& b = drives_[1]->feedback();
  const Eigen::Vector2d q(a.position_rad, b.position_rad);
  const Eigen::Vector2d qdot(a.velocity_rad_s, b.velocity_rad_s);
  const Eigen::Vector2d x = arm_.Tip(q);
  const Eigen::Vector2d xdot = arm_.TipVelocity(q, qdot);
  std::span<double> held = mutable_cache(c);
  const double values[12] = {q[0],
                             q[1],
                             qdot[0],
                             qdot[1],
                             x[0],
                             x[1],
                             xdot[0],
                             xdot[1],
                             a.current_a,
                             b.current_a,
                             static_cast<double>(a.state),
                             static_cast<double>(b.state)};
  for (int i = 0; i < 12; ++i) held[i] = values[i];
}

void Epos2ArmBlock::Publish(const Context& c) const {
  const Eigen::Vector2d& u = EvalInput(c, command_);
  double setpoints[2];
  for (int j = 0; j < 2; ++j) setpoints[j] = current_mode_ ? trains_[j].MotorCurrent(u[j]) : u[j];
  const CommandDecision decision = gate_.Review(c.time(), setpoints);
  bool accepted = true;
  switch (decision.action) {
    case CommandDecision::Action::kSend:
      for (int j = 0; j < 2; ++j)
        accepted = (current_mode_ ? drives_[j]->SendCurrentSetpoint(setpoints[j])
                                  : drives_[j]->SendSetpoint(setpoints[j])) &&
                   accepted;
      break;
    case CommandDecision::Action::kQuickStop:
      for (epos2::Epos2Drive* d : drives_) d->RequestQuickStop(epos2::Epos2Drive::Clock::now());
      break;
    case CommandDecision::Action::kNone:
      break;
  }
  gate_.Sent(decision, setpoints, accepted);
}

}  // namespace forcesync::hardware::world
