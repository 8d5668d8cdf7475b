#include "systems/framework/leaf_system.h"

#include <cmath>

namespace forcesync::systems {

void LeafSystem::DoCalcTimeDerivatives(const Context&, std::span<double>) const {
  throw DiagramError("block '" + path() +
                     "' declares continuous state but does not override DoCalcTimeDerivatives");
}

namespace {
void CheckNames(const std::string& block, const char* what, int names, Eigen::Index size) {
  if (names != 0 && static_cast<Eigen::Index>(names) != size)
    throw DiagramError("block '" + block + "': " + std::to_string(names) + " " + what +
                       " names for a " + what + " of size " + std::to_string(size));
}
}  // namespace

void LeafSystem::DeclareContinuousState(const Eigen::VectorXd& initial, StateNames names) {
  if (initial_continuous_.size() != 0)
    throw DiagramError("block '" + name() + "' declares its continuous state twice");
  CheckNames(name(), "continuous state", names.size(), initial.size());
  initial_continuous_ = initial;
  continuous_names_ = std::move(names);
}

void LeafSystem::DeclareDiscreteState(const Eigen::VectorXd& initial, StateNames names) {
  if (initial_discrete_.size() != 0)
    throw DiagramError("block '" + name() + "' declares its discrete state twice");
  CheckNames(name(), "discrete state", names.size(), initial.size());
  initial_discrete_ = initial;
  discrete_names_ = std::move(names);
}

void LeafSystem::DeclareCache(const Eigen::VectorXd& initial) {
  if (initial_cache_.size() != 0)
    throw DiagramError("block '" + name() + "' declares its cache twice");
  initial_cache_ = initial;
}

std::string LeafSystem::ContinuousStateName(int i) const {
  return continuous_names_.empty() ? "xc[" + std::to_string(i) + "]" : continuous_names_.Name(i);
}

std::string LeafSystem::DiscreteStateName(int i) const {
  return discrete_names_.empty() ? "xd[" + std::to_string(i) + "]" : discrete_names_.Name(i);
}

void LeafSystem::DeclarePeriodicDiscreteUpdate(double period, double offset, UpdateFunction update,
                                               Feedthrough reads) {
  CheckPositive("block '" + name() + "': update period [s]", period);
  CheckNonNegative("block '" + name() + "': update offset [s]", offset);
  for (int i : reads.inputs())
    if (i < 0 || i >= num_input_ports())
      throw DiagramError("block '" + name() + "': an update declares that it reads input " +
                         std::to_string(i) + ", which does not exist (declare inputs first)");
  updates_.push_back({period, offset, std::move(update), std::move(reads)});
}

void LeafSystem::DeclarePeriodicPublish(double period, double offset, PublishFunction publish) {
  CheckPositive("block '" + name() + "': publish period [s]", period);
  CheckNonNegative("block '" + name() + "': publish offset [s]", offset);
  publishes_.push_back({period, offset, std::move(publish)});
}

int LeafSystem::DeclareNumericParameter(std::string name, double default_value, double lower,
                                        double upper, std::string unit) {
  for (const auto& p : parameters_)
    if (p.name == name)
      throw ParameterError("block '" + this->name() + "' already has a parameter '" + name + "'");
  CheckParameterRange("block '" + this->name() + "': parameter " + name, default_value, lower,
                      upper);
  parameters_.push_back({std::move(name), default_value, lower, upper, std::move(unit), 0.0});
  return static_cast<int>(parameters_.size()) - 1;
}

void LeafSystem::DeclareParameterRamp(int index, double seconds) {
  if (index < 0 || index >= static_cast<int>(parameters_.size()))
    throw ParameterError("block '" + name() + "': DeclareParameterRamp: no parameter number " +
                         std::to_string(index) + " (it has " + std::to_string(parameters_.size()) +
                         ")");
  CheckPositive(
      "block '" + name() + "': ramp time of parameter " + parameters_[index].name + " [s]",
      seconds);
  parameters_[index].ramp_time = seconds;
}

void LeafSystem::OnParameterChanged(Context&, int, double) const {}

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
