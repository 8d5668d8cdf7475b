#pragma once

#include <limits>
#include <span>

#include "systems/framework/leaf_system.h"
#include "systems/primitives/signal_traits.h"

namespace forcesync::primitives {

/// First-order low-pass filter (continuous), elementwise: τ y' = u − y, unit DC gain.
/// Step response from y(0) = 0: y(t) = 1 − e^{−t/τ}.
///
///        ┌──────────────────┐
///   u ──▶│ FirstOrderFilter │──▶ y        u, y: T (double or fixed-size Eigen vector), one unit
///        └──────────────────┘
/// State: y (kSignalSize<T> continuous, named "y" or "y[i]"), y(0) = `initial` (default 0).
/// No direct feedthrough.
/// Parameter "tau" τ [s] > 0 and finite (numeric, in the systems::Context, so sweeps can set it);
/// `initial` every component finite. Refused otherwise with systems::ParameterError.
template <Signal T>
class FirstOrderFilter final : public systems::LeafSystem {
 public:
  FirstOrderFilter(std::string name, double tau, const T& initial = SignalConstant<T>(0.0))
      : systems::LeafSystem(std::move(name)) {
    const std::string label = internal::BlockLabel("FirstOrderFilter", this->name());
    systems::CheckPositive(label + ": tau [s]", tau);
    internal::CheckFiniteSignal(label, "initial", initial);
    u_ = DeclareInputPort<T>("u");
    tau_ = DeclareNumericParameter("tau", tau, std::numeric_limits<double>::min(),
                                   std::numeric_limits<double>::max(), "s");
    DeclareContinuousState(SignalToVectorXd(initial),
                           internal::ComponentLabels("y", kSignalSize<T>));
    y_ = DeclareOutputPort<T>(
        "y",
        [this](const systems::Context& c, T* y) { *y = LoadSignal<T>(continuous_state(c).data()); },
        systems::Feedthrough::None());
  }
  const systems::InputPort<T>& get_input() const { return u_; }
  const systems::OutputPort<T>& get_output() const { return y_; }

  void DoCalcTimeDerivatives(const systems::Context& c, std::span<double> d) const override {
    const T y = LoadSignal<T>(continuous_state(c).data());
    StoreSignal<T>((EvalInput(c, u_) - y) / parameter(c, tau_), d.data());
  }

 private:
  systems::InputPort<T> u_;
  systems::OutputPort<T> y_;
  int tau_;
};

}  // namespace forcesync::primitives
