#include "systems/framework/leaf_system.h"

#include <cmath>

namespace forcesync::systems {

void LeafSystem::DoCalcTimeDerivatives(const Context&, std::span<double>) const {
  throw DiagramError("block '" + path() +
                     "' declares continuous state but does not override DoCalcTimeDerivatives");
}

void LeafSystem::DeclareContinuousState(const Eigen::VectorXd& initial,
                                        std::vector<std::string> names) {
  if (initial_continuous_.size() != 0)
    throw DiagramError("block '" + name() + "' declares its continuous state twice");
  if (!names.empty() && static_cast<Eigen::Index>(names.size()) != initial.size())
    throw DiagramError("block '" + name() + "': " + std::to_string(names.size()) +
                       " state names for a continuous state of size " +
                       std::to_string(initial.size()));
  initial_continuous_ = initial;
  continuous_names_ = std::move(names);
}

void LeafSystem::DeclareDiscreteState(const Eigen::VectorXd& initial) {
  if (initial_discrete_.size() != 0)
    throw DiagramError("block '" + name() + "' declares its discrete state twice");
  initial_discrete_ = initial;
}

void LeafSystem::DeclarePeriodicDiscreteUpdate(
    double period, double offset, std::function<void(const Context&, std::span<double>)> update) {
  CheckPositive("block '" + name() + "': update period [s]", period);
  CheckNonNegative("block '" + name() + "': update offset [s]", offset);
  updates_.push_back({period, offset, std::move(update)});
}

int LeafSystem::DeclareNumericParameter(std::string name, double default_value, double lower,
                                        double upper) {
  for (const auto& p : parameters_)
    if (p.name == name)
      throw ParameterError("block '" + this->name() + "' already has a parameter '" + name + "'");
  CheckParameterRange("block '" + this->name() + "': parameter " + name, default_value, lower,
                      upper);
  parameters_.push_back({std::move(name), default_value, lower, upper});
  return static_cast<int>(parameters_.size()) - 1;
}

int LeafSystem::GetParameterIndex(std::string_view name) const {
  std::string known;
  for (size_t i = 0; i < parameters_.size(); ++i) {
    if (parameters_[i].name == name) return static_cast<int>(i);
    known += (known.empty() ? "" : ", ") + parameters_[i].name;
  }
  throw ParameterError("block '" + path() + "' has no parameter '" + std::string(name) +
                       "'; its parameters are: " + (known.empty() ? "(none)" : known));
}

}  // namespace forcesync::systems
