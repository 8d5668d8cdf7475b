#pragma once

#include <Eigen/Core>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "systems/framework/context.h"
#include "systems/framework/system.h"

namespace forcesync::systems {

/// A block: the unit that computes. A subclass declares, in its constructor,
/// - input ports:   `u_ = DeclareInputPort<Eigen::Vector2d>("u");`
/// - output ports:  `DeclareOutputPort<Eigen::Vector2d>("y", [this](const Context& c,
/// Eigen::Vector2d* y) {...},
///                   Feedthrough::On({u_.index()}));`
/// - continuous state (one slice of the diagram's flat state vector) and overrides
///   DoCalcTimeDerivatives,
/// - discrete state (one vector) and any number of periodic updates (period, offset) that change it
/// in
///   place,
/// - numeric parameters with an allowed range, held in the Context so sweeps can vary them.
/// Reading inputs, state and parameters goes through the accessors below; none allocates.
class LeafSystem : public System {
 public:
  /// One periodic discrete update: runs at t = offset + k·period, k = 0, 1, 2, …
  struct PeriodicUpdate {
    double period;
    double offset;
    std::function<void(const Context&, std::span<double>)>
        update;  ///< writes the new state in place
  };
  struct NumericParameter {
    std::string name;
    double default_value;
    double lower;
    double upper;
  };

  bool is_diagram() const final { return false; }

  int continuous_state_size() const { return static_cast<int>(initial_continuous_.size()); }
  int discrete_state_size() const { return static_cast<int>(initial_discrete_.size()); }
  const Eigen::VectorXd& initial_continuous_state() const { return initial_continuous_; }
  const Eigen::VectorXd& initial_discrete_state() const { return initial_discrete_; }
  const std::vector<std::string>& continuous_state_names() const { return continuous_names_; }
  const std::vector<PeriodicUpdate>& periodic_updates() const { return updates_; }
  const std::vector<NumericParameter>& numeric_parameters() const { return parameters_; }
  /// Index of a parameter by name; throws ParameterError naming the block and its parameters.
  int GetParameterIndex(std::string_view name) const;

  /// Writes the time derivatives of this block's continuous state. Called by the simulator with the
  /// outputs that blocks with continuous state read evaluated at the current (t, x) (the block's
  /// own inputs are current; other outputs of the diagram may not be).
  virtual void DoCalcTimeDerivatives(const Context& context, std::span<double> derivatives) const;

  /// The block's index in its root's flat layout (assigned when the root makes a context).
  int leaf_index() const { return leaf_index_; }

 protected:
  explicit LeafSystem(std::string name) : System(std::move(name)) {}

  template <typename T>
  InputPort<T> DeclareInputPort(std::string name, const T& model = DefaultPortValue<T>()) {
    return InputPort<T>(&AddInputPort(std::move(name), std::make_unique<Value<T>>(model)));
  }
  /// `calc(context, T* out)` writes the value. `model` fixes the size of dynamic types.
  template <typename T, typename Calc>
  OutputPort<T> DeclareOutputPort(std::string name, Calc calc, Feedthrough feedthrough,
                                  const T& model = DefaultPortValue<T>()) {
    auto erased = [calc = std::move(calc)](const Context& c, AbstractValue& v) {
      calc(c, &static_cast<Value<T>&>(v).value);
    };
    return OutputPort<T>(&AddOutputPort(std::move(name), std::make_unique<Value<T>>(model),
                                        std::move(erased), std::move(feedthrough)));
  }
  /// Declares the block's continuous state with its initial value (and optional component names).
  void DeclareContinuousState(const Eigen::VectorXd& initial, std::vector<std::string> names = {});
  /// Declares the block's discrete state with its initial value.
  void DeclareDiscreteState(const Eigen::VectorXd& initial);
  /// Adds a periodic update of the discrete state; period > 0, offset ≥ 0.
  void DeclarePeriodicDiscreteUpdate(double period, double offset,
                                     std::function<void(const Context&, std::span<double>)> update);
  /// Declares a scalar parameter; the default must lie in [lower, upper]. Returns its index.
  int DeclareNumericParameter(std::string name, double default_value, double lower, double upper);

  // --- accessors for calc, derivative and update functions (no allocation, no look-up) ---
  template <typename T>
  const T& EvalInput(const Context& context, const InputPort<T>& port) const {
    return static_cast<const Value<T>*>(context.leaf_data(leaf_index_).inputs[port.index()])->value;
  }
  std::span<const double> continuous_state(const Context& context) const {
    const auto& d = context.leaf_data(leaf_index_);
    return {context.continuous_state().data() + d.xc_begin, static_cast<size_t>(d.xc_size)};
  }
  template <int N>
  Eigen::Map<const Eigen::Matrix<double, N, 1>> continuous_state(const Context& context) const {
    return Eigen::Map<const Eigen::Matrix<double, N, 1>>(context.continuous_state().data() +
                                                         context.leaf_data(leaf_index_).xc_begin);
  }
  std::span<const double> discrete_state(const Context& context) const {
    const auto& d = context.leaf_data(leaf_index_);
    return {context.discrete_state().data() + d.xd_begin, static_cast<size_t>(d.xd_size)};
  }
  double parameter(const Context& context, int index) const {
    return context.parameters()[context.leaf_data(leaf_index_).p_begin + index];
  }

 private:
  friend class FlatSystem;
  Eigen::VectorXd initial_continuous_;
  std::vector<std::string> continuous_names_;
  Eigen::VectorXd initial_discrete_;
  std::vector<PeriodicUpdate> updates_;
  std::vector<NumericParameter> parameters_;
  mutable int leaf_index_ = 0;
};

}  // namespace forcesync::systems
