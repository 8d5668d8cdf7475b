#include "systems/framework/context.h"

#include "systems/framework/flat_system.h"
#include "systems/framework/framework_error.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::systems {

Context::Context(std::shared_ptr<const FlatSystem> flat) : flat_(std::move(flat)) {
  const FlatSystem& f = *flat_;
  xc_.setZero(f.num_continuous_states());
  xd_.setZero(f.num_discrete_states());
  p_.setZero(f.num_parameters());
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
    xc_.segment(leaf.xc_begin, leaf.xc_size) = leaf.system->initial_continuous_state();
    xd_.segment(leaf.xd_begin, leaf.xd_size) = leaf.system->initial_discrete_state();
    const auto& params = leaf.system->numeric_parameters();
    for (int k = 0; k < leaf.p_size; ++k) p_[leaf.p_begin + k] = params[k].default_value;
    for (FlatSystem::Source s : leaf.input_sources)
      d.inputs.push_back(s >= 0 ? outputs_[s].get() : fixed_inputs_[-1 - s].get());
    for (int k = 0; k < leaf.system->num_output_ports(); ++k)
      d.outputs.push_back(outputs_[leaf.output_begin + k].get());
  }
  for (int i : f.eval_order()) eval_.push_back({&f.outputs()[i]->calc(), outputs_[i].get()});
  for (int i : f.continuous_eval_order())
    continuous_eval_.push_back({&f.outputs()[i]->calc(), outputs_[i].get()});
  for (int i : f.derivative_eval_order())
    derivative_eval_.push_back({&f.outputs()[i]->calc(), outputs_[i].get()});
}

Context::~Context() = default;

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
