#pragma once

#include <Eigen/Core>
#include <memory>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "systems/framework/abstract_value.h"
#include "systems/framework/input_port.h"
#include "systems/framework/output_port.h"

namespace forcesync::systems {

class System;
class FlatSystem;

/// Everything that changes during a run of one root system: time, one flat continuous-state vector
/// (each block owns a contiguous slice), one flat discrete-state vector, the numeric parameters and
/// the values of every output port (a cache that evaluation overwrites in the root's static order;
/// there is no invalidation). Made once by System::CreateDefaultContext(); stepping allocates
/// nothing. Not copyable: make a second context for a second run.
class Context {
 public:
  /// Per-block view into the flat arrays; used by LeafSystem's accessors.
  struct LeafData {
    int xc_begin = 0, xc_size = 0;
    int xd_begin = 0, xd_size = 0;
    int p_begin = 0, p_size = 0;
    std::vector<const AbstractValue*> inputs;  ///< the output value each input reads
    std::vector<AbstractValue*> outputs;
  };

  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  double time() const { return time_; }
  void SetTime(double t) { time_ = t; }

  const Eigen::VectorXd& continuous_state() const { return xc_; }
  Eigen::VectorXd& mutable_continuous_state() { return xc_; }
  const Eigen::VectorXd& discrete_state() const { return xd_; }
  Eigen::VectorXd& mutable_discrete_state() { return xd_; }
  const Eigen::VectorXd& parameters() const { return p_; }

  /// The slice of `block` (a leaf of this context's root). Setters check the size and name the
  /// block.
  Eigen::VectorXd GetContinuousState(const System& block) const;
  void SetContinuousState(const System& block, const Eigen::VectorXd& value);
  Eigen::VectorXd GetDiscreteState(const System& block) const;
  void SetDiscreteState(const System& block, const Eigen::VectorXd& value);
  /// Numeric parameters by block and name; SetParameter refuses values out of the declared range.
  double GetParameter(const System& block, std::string_view name) const;
  void SetParameter(const System& block, std::string_view name, double value);

  /// Gives an input port of the root system a value (a root's inputs have no source otherwise).
  template <typename T>
  void FixInputPort(const InputPort<T>& port, const std::type_identity_t<T>& value) {
    AbstractValue& slot = FixedInputSlot(port.base());
    CheckFixedSize(port.base(), PortTraits<T>::Size(value));
    static_cast<Value<T>&>(slot).value = value;
  }
  /// The value of an output port as last evaluated (see System::CalcOutputs via EvalOutputs()).
  template <typename T>
  const T& GetOutput(const OutputPort<T>& port) const {
    return static_cast<const Value<T>&>(OutputValue(port.base())).value;
  }
  const AbstractValue& OutputValue(const OutputPortBase& port) const;

  /// Evaluates every output port of the tree at the current time and state, in the static order.
  void EvalOutputs() const;
  /// Evaluates only the outputs that can change between events (FlatSystem::continuous_eval_order);
  /// the simulator's right-hand side uses it. The others must be current (they are after any
  /// EvalOutputs() or discrete event).
  void EvalContinuousOutputs() const;
  /// Evaluates only what derivative functions read (FlatSystem::derivative_eval_order).
  void EvalDerivativeInputs() const;

  const FlatSystem& flat() const { return *flat_; }
  const LeafData& leaf_data(int leaf_index) const { return leaves_[leaf_index]; }
  /// Output value by flat index (FlatSystem numbering).
  AbstractValue& output_value(int flat_index) const { return *outputs_[flat_index]; }

 private:
  friend class System;
  explicit Context(std::shared_ptr<const FlatSystem> flat);
  AbstractValue& FixedInputSlot(const InputPortBase& port);
  static void CheckFixedSize(const InputPortBase& port, int size);
  const LeafData& DataOf(const System& block) const;

  std::shared_ptr<const FlatSystem> flat_;
  double time_ = 0.0;
  Eigen::VectorXd xc_;
  Eigen::VectorXd xd_;
  Eigen::VectorXd p_;
  std::vector<std::unique_ptr<AbstractValue>> outputs_;
  std::vector<std::unique_ptr<AbstractValue>> fixed_inputs_;
  std::vector<LeafData> leaves_;
  struct EvalItem {
    const OutputPortBase::CalcFunction* calc;
    AbstractValue* value;
  };
  std::vector<EvalItem> eval_;  ///< the evaluation order, resolved to functions and slots
  std::vector<EvalItem> continuous_eval_;
  std::vector<EvalItem> derivative_eval_;
};

}  // namespace forcesync::systems
