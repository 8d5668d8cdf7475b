#include "systems/framework/context.h"

#include <algorithm>
#include <cmath>

#include "systems/framework/flat_system.h"
#include "systems/framework/framework_error.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::systems {

Context::Context(std::shared_ptr<const FlatSystem> flat) : flat_(std::move(flat)) {
  const FlatSystem& f = *flat_;
  xc_.setZero(f.num_continuous_states());
  xd_.setZero(f.num_discrete_states());
  p_.setZero(f.num_parameters());
  cache_.setZero(f.num_cache_entries());
  outputs_.reserve(f.outputs().size());
  for (const OutputPortBase* port : f.outputs()) outputs_.push_back(port->model_value().Clone());
  const System& root = f.root();
  for (int i = 0; i < root.num_input_ports(); ++i)
    fixed_inputs_.push_back(root.input_port(i).model_value().Clone());
  leaves_.resize(f.leaves().size());
  for (size_t l = 0; l < f.leaves().size(); ++l) {
    const FlatSystem::Leaf& leaf = f.leaves()[l];
    LeafData& d = leaves_[l];
    d.xc_begin = leaf.xc_begin;
    d.xc_size = leaf.xc_size;
    d.xd_begin = leaf.xd_begin;
    d.xd_size = leaf.xd_size;
    d.p_begin = leaf.p_begin;
    d.p_size = leaf.p_size;
    d.cache_begin = leaf.cache_begin;
    d.cache_size = leaf.cache_size;
    xc_.segment(leaf.xc_begin, leaf.xc_size) = leaf.system->initial_continuous_state();
    xd_.segment(leaf.xd_begin, leaf.xd_size) = leaf.system->initial_discrete_state();
    cache_.segment(leaf.cache_begin, leaf.cache_size) = leaf.system->initial_cache();
    const auto& params = leaf.system->numeric_parameters();
    for (int k = 0; k < leaf.p_size; ++k) p_[leaf.p_begin + k] = params[k].default_value;
    d.input_begin = leaf.input_begin;
    d.input_size = static_cast<int>(leaf.input_sources.size());
    inputs_.resize(static_cast<size_t>(leaf.input_begin) + leaf.input_sources.size());
    for (int k = 0; k < d.input_size; ++k) {
      const FlatSystem::Source s = leaf.input_sources[k];
      inputs_[leaf.input_begin + k] = s >= 0 ? outputs_[s].get() : fixed_inputs_[-1 - s].get();
    }
  }
  for (int i : f.eval_order()) eval_.push_back({&f.outputs()[i]->calc(), outputs_[i].get()});
  for (int i : f.continuous_eval_order())
    continuous_eval_.push_back({&f.outputs()[i]->calc(), outputs_[i].get()});
  for (int i : f.derivative_eval_order())
    derivative_eval_.push_back({&f.outputs()[i]->calc(), outputs_[i].get()});
}

Context::~Context() = default;

std::unique_ptr<Context> Context::Clone() const {
  std::unique_ptr<Context> copy(new Context(flat_));
  copy->SetFrom(*this);
  return copy;
}

void Context::SetFrom(const Context& other) {
  if (other.flat_ != flat_)
    throw DiagramError("Context::SetFrom: the source context belongs to '" +
                       other.flat_->root().name() + "', not to this context's system '" +
                       flat_->root().name() + "' (or to another build of it)");
  time_ = other.time_;
  events_done_time_ = other.events_done_time_;
  xc_serial_ = other.xc_serial_;
  xc_ = other.xc_;  // same sizes: Eigen assigns in place
  xd_ = other.xd_;
  p_ = other.p_;
  cache_ = other.cache_;
  for (size_t i = 0; i < outputs_.size(); ++i) outputs_[i]->SetFrom(*other.outputs_[i]);
  for (size_t i = 0; i < fixed_inputs_.size(); ++i)
    fixed_inputs_[i]->SetFrom(*other.fixed_inputs_[i]);
}

Eigen::VectorXd Context::GetDynamicState() const {
  Eigen::VectorXd out(num_dynamic_states());
  GetDynamicState(std::span<double>(out.data(), static_cast<size_t>(out.size())));
  return out;
}

void Context::GetDynamicState(std::span<double> out) const {
  if (static_cast<int>(out.size()) != num_dynamic_states())
    throw DiagramError("Context::GetDynamicState: buffer of size " + std::to_string(out.size()) +
                       " given; the dynamic state of '" + flat_->root().name() + "' has size " +
                       std::to_string(num_dynamic_states()));
  std::copy(xc_.data(), xc_.data() + xc_.size(), out.data());
  std::copy(xd_.data(), xd_.data() + xd_.size(), out.data() + xc_.size());
}

void Context::SetDynamicState(std::span<const double> value) {
  if (static_cast<int>(value.size()) != num_dynamic_states())
    throw DiagramError("Context::SetDynamicState: vector of size " + std::to_string(value.size()) +
                       " given; the dynamic state of '" + flat_->root().name() + "' has size " +
                       std::to_string(num_dynamic_states()));
  xc_serial_ += 1.0;
  std::copy(value.data(), value.data() + xc_.size(), xc_.data());
  std::copy(value.data() + xc_.size(), value.data() + value.size(), xd_.data());
}

std::vector<std::string> Context::DynamicStateNames() const {
  std::vector<std::string> names(num_dynamic_states());
  for (const FlatSystem::Leaf& leaf : flat_->leaves()) {
    const std::string prefix = leaf.system->path() + ".";
    for (int i = 0; i < leaf.xc_size; ++i)
      names[leaf.xc_begin + i] = prefix + leaf.system->ContinuousStateName(i);
    for (int i = 0; i < leaf.xd_size; ++i)
      names[xc_.size() + leaf.xd_begin + i] = prefix + leaf.system->DiscreteStateName(i);
  }
  return names;
}

std::vector<ParameterInfo> Context::ParameterInfos() const {
  std::vector<ParameterInfo> out(p_.size());
  for (const FlatSystem::Leaf& leaf : flat_->leaves()) {
    const auto& params = leaf.system->numeric_parameters();
    for (int i = 0; i < leaf.p_size; ++i)
      out[leaf.p_begin + i] = {leaf.system->path() + "." + params[i].name,
                               params[i].default_value,
                               params[i].lower,
                               params[i].upper,
                               params[i].unit,
                               params[i].ramp_time};
  }
  return out;
}

void Context::SetParameterVector(const Eigen::VectorXd& value) {
  if (value.size() != p_.size())
    throw ParameterError("Context::SetParameterVector: " + std::to_string(value.size()) +
                         " values given; '" + flat_->root().name() + "' has " +
                         std::to_string(p_.size()) + " parameters");
  for (const FlatSystem::Leaf& leaf : flat_->leaves()) {
    const auto& params = leaf.system->numeric_parameters();
    for (int i = 0; i < leaf.p_size; ++i)
      CheckParameterRange("block '" + leaf.system->path() + "': parameter " + params[i].name,
                          value[leaf.p_begin + i], params[i].lower, params[i].upper);
  }
  p_ = value;
}

void Context::SetParameterAt(int index, double value) {
  if (index < 0 || index >= p_.size())
    throw ParameterError("Context::SetParameterAt: no parameter number " + std::to_string(index) +
                         "; '" + flat_->root().name() + "' has " + std::to_string(p_.size()));
  for (const FlatSystem::Leaf& leaf : flat_->leaves()) {
    if (index < leaf.p_begin || index >= leaf.p_begin + leaf.p_size) continue;
    const auto& p = leaf.system->numeric_parameters()[index - leaf.p_begin];
    if (!(std::isfinite(value) && value >= p.lower && value <= p.upper))
      CheckParameterRange("block '" + leaf.system->path() + "': parameter " + p.name, value,
                          p.lower, p.upper);
    break;
  }
  p_[index] = value;
}

void Context::EvalOutputs() const {
  for (const EvalItem& item : eval_) (*item.calc)(*this, *item.value);
}

void Context::EvalContinuousOutputs() const {
  for (const EvalItem& item : continuous_eval_) (*item.calc)(*this, *item.value);
}

void Context::EvalDerivativeInputs() const {
  for (const EvalItem& item : derivative_eval_) (*item.calc)(*this, *item.value);
}

const Context::LeafData& Context::DataOf(const System& block) const {
  const int index = flat_->LeafIndexOf(block);
  if (index < 0)
    throw DiagramError("system '" + block.path() + "' is not a block of the diagram '" +
                       flat_->root().name() + "' this context belongs to");
  return leaves_[index];
}

namespace {
void CheckSize(const System& block, const char* what, Eigen::Index have, int want) {
  if (have != want)
    throw DiagramError("block '" + block.path() + "': " + what + " of size " +
                       std::to_string(have) + " given; it has size " + std::to_string(want));
}
}  // namespace

Eigen::VectorXd Context::GetContinuousState(const System& block) const {
  const LeafData& d = DataOf(block);
  return xc_.segment(d.xc_begin, d.xc_size);
}

void Context::SetContinuousState(const System& block, const Eigen::VectorXd& value) {
  const LeafData& d = DataOf(block);
  CheckSize(block, "continuous state", value.size(), d.xc_size);
  xc_serial_ += 1.0;
  xc_.segment(d.xc_begin, d.xc_size) = value;
}

Eigen::VectorXd Context::GetDiscreteState(const System& block) const {
  const LeafData& d = DataOf(block);
  return xd_.segment(d.xd_begin, d.xd_size);
}

void Context::SetDiscreteState(const System& block, const Eigen::VectorXd& value) {
  const LeafData& d = DataOf(block);
  CheckSize(block, "discrete state", value.size(), d.xd_size);
  xd_.segment(d.xd_begin, d.xd_size) = value;
}

double Context::GetParameter(const System& block, std::string_view name) const {
  const LeafData& d = DataOf(block);
  const auto& leaf = static_cast<const LeafSystem&>(block);
  return p_[d.p_begin + leaf.GetParameterIndex(name)];
}

void Context::SetParameter(const System& block, std::string_view name, double value) {
  const LeafData& d = DataOf(block);
  const auto& leaf = static_cast<const LeafSystem&>(block);
  const int index = leaf.GetParameterIndex(name);
  const auto& decl = leaf.numeric_parameters()[index];
  CheckParameterRange("block '" + block.path() + "': parameter " + decl.name, value, decl.lower,
                      decl.upper);
  p_[d.p_begin + index] = value;
}

AbstractValue& Context::FixedInputSlot(const InputPortBase& port) {
  if (&port.system() != &flat_->root())
    throw DiagramError("FixInputPort: " + port.FullName() +
                       " is not an input port of the root system '" + flat_->root().name() + "'");
  return *fixed_inputs_[port.index()];
}

void Context::CheckFixedSize(const InputPortBase& port, int size) {
  if (size != port.size())
    throw DiagramError("FixInputPort: value of size " + std::to_string(size) + " given for " +
                       port.FullName() + ", which has size " + std::to_string(port.size()));
}

const AbstractValue& Context::OutputValue(const OutputPortBase& port) const {
  const int index = flat_->FlatOutputIndex(port);
  if (index < 0)
    throw DiagramError("output port " + port.FullName() + " is not part of the diagram '" +
                       flat_->root().name() + "'");
  return *outputs_[index];
}

}  // namespace forcesync::systems
