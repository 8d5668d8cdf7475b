#include "hardware/world/hand_force_sensor_block.h"

#include <stdexcept>

#include "systems/framework/framework_error.h"

namespace forcesync::hardware::world {

using systems::Context;
using systems::Feedthrough;

namespace {
const SensorToHandMapping& Checked(const SensorToHandMapping& m, const std::string& name) {
  const std::vector<std::string> problems = Problems(m, "sensor_to_hand.");
  if (!problems.empty()) {
    std::string text = "HandForceSensorBlock '" + name + "':";
    for (const std::string& p : problems) text += "\n  " + p;
    throw std::invalid_argument(text);
  }
  return m;
}
}  // namespace

HandForceSensorBlock::HandForceSensorBlock(std::string name, const JointTorqueSensor& sensor,
                                           const SensorToHandMapping& mapping, double period)
    : LeafSystem(std::move(name)), sensor_(sensor), mapping_(Checked(mapping, this->name())) {
  systems::CheckPositive("HandForceSensorBlock '" + this->name() + "': period [s]", period);
  q_ = DeclareInputPort<Eigen::Vector4d>("joint_state");
  DeclareCache(Eigen::VectorXd::Zero(6));
  DeclarePeriodicDiscreteUpdate(period, 0.0, &HandForceSensorBlock::Latch);
  const auto held = Feedthrough::None().TimeInvariant();
  f_ = DeclareOutputPort<double>(
      "interaction_force", [this](const Context& c, double* y) { *y = cache(c)[0]; }, held);
  hand_ = DeclareOutputPort<Eigen::Vector2d>(
      "hand_force",
      [this](const Context& c, Eigen::Vector2d* y) {
        *y = Eigen::Vector2d(cache(c)[1], cache(c)[2]);
      },
      held);
  age_ = DeclareOutputPort<double>(
      "sensor_age", [this](const Context& c, double* y) { *y = cache(c)[3]; }, held);
  status_ = DeclareOutputPort<double>(
      "sensor_status", [this](const Context& c, double* y) { *y = cache(c)[4]; }, held);
  force_ = DeclareOutputPort<double>(
      "contact_force", [this](const Context& c, double* y) { *y = cache(c)[5]; }, held);
}

void HandForceSensorBlock::Latch(const Context& c, std::span<double>) const {
  const Eigen::Vector4d& x = EvalInput(c, q_);
  const JointTorqueReading& r = sensor_.reading();
  const std::array<double, 2> base = HandForceInBaseFrame(mapping_, x[0], x[1], r.wrench);
  std::span<double> held = mutable_cache(c);
  held[0] = mapping_.sign * base[0];
  held[1] = base[0];
  held[2] = base[1];
  held[3] = r.age_s;
  held[4] = static_cast<double>(r.status);
  held[5] = r.force_n;
}

}  // namespace forcesync::hardware::world
