#pragma once

#include <limits>
#include <span>

#include "systems/framework/leaf_system.h"
#include "systems/primitives/signal_traits.h"

namespace forcesync::primitives {

using systems::Context;
using systems::Feedthrough;
using systems::InputPort;
using systems::LeafSystem;
using systems::OutputPort;

/// First-order low-pass filter (continuous), elementwise: τ y' = u − y, unit DC gain.
/// Step response from y(0) = 0: y(t) = 1 − e^{−t/τ}.
///
///        ┌──────────────────┐
///   u ──▶│ FirstOrderFilter │──▶ y        u, y: T (double or fixed-size Eigen vector), one unit
///        └──────────────────┘
/// State: y (kSignalSize<T> continuous, named "y" or "y[i]"), y(0) = `initial` (default 0).
/// No direct feedthrough.
/// Parameter "tau" τ [s] > 0 and finite (numeric, in the Context, so sweeps can set it);
/// `initial` every component finite. Refused otherwise with systems::ParameterError.
template <Signal T>
class FirstOrderFilter final : public LeafSystem {
 public:
  FirstOrderFilter(std::string name, double tau, const T& initial = SignalConstant<T>(0.0))
      : LeafSystem(std::move(name)) {
    const std::string label = internal::BlockLabel("FirstOrderFilter", this->name());
    systems::CheckPositive(label + ": tau [s]", tau);
    internal::CheckFiniteSignal(label, "initial", initial);
    u_ = DeclareInputPort<T>("u");
    tau_ = DeclareNumericParameter("tau", tau, std::numeric_limits<double>::min(),
                                   std::numeric_limits<double>::max());
    DeclareContinuousState(SignalToVectorXd(initial),
                           internal::ComponentLabels("y", kSignalSize<T>));
    y_ = DeclareOutputPort<T>(
        "y", [this](const Context& c, T* y) { *y = LoadSignal<T>(continuous_state(c).data()); },
        Feedthrough::None());
  }
  const InputPort<T>& get_input() const { return u_; }
  const OutputPort<T>& get_output() const { return y_; }

  void DoCalcTimeDerivatives(const Context& c, std::span<double> d) const override {
    const T y = LoadSignal<T>(continuous_state(c).data());
    StoreSignal<T>((EvalInput(c, u_) - y) / parameter(c, tau_), d.data());
  }

 private:
  InputPort<T> u_;
  OutputPort<T> y_;
  int tau_;
};

}  // namespace forcesync::primitives
