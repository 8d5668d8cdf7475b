#pragma once

#include <span>

#include "systems/framework/leaf_system.h"
#include "systems/primitives/signal_traits.h"

namespace forcesync::primitives {

using systems::Context;
using systems::Feedthrough;
using systems::InputPort;
using systems::LeafSystem;
using systems::OutputPort;

/// Sample and hold (discrete): at t_k = offset + k·period (k = 0, 1, …) the input is sampled into
/// the state; the output is the held sample, y(t) = u(t_k) for t_k ≤ t < t_{k+1}.
///
///        ┌───────────────┐
///   u ──▶│ ZeroOrderHold │──▶ y        u, y: T (double or fixed-size Eigen vector), one unit
///        └───────────────┘
/// State: the held sample (kSignalSize<T> discrete), `initial` (default 0) before the first sample.
/// No direct feedthrough (y reads the discrete state only), so it breaks algebraic loops; the
/// output is time-invariant (evaluated at events only), and within one event blocks downstream see
/// the new sample. Parameters (fixed at construction): `period` [s] > 0, `offset` [s] ≥ 0 (both
/// finite), `initial` every component finite. Refused otherwise with systems::ParameterError.
template <Signal T>
class ZeroOrderHold final : public LeafSystem {
 public:
  ZeroOrderHold(std::string name, double period, double offset = 0.0,
                const T& initial = SignalConstant<T>(0.0))
      : LeafSystem(std::move(name)), period_(period), offset_(offset) {
    const std::string label = internal::BlockLabel("ZeroOrderHold", this->name());
    systems::CheckPositive(label + ": period [s]", period);
    systems::CheckNonNegative(label + ": offset [s]", offset);
    internal::CheckFiniteSignal(label, "initial", initial);
    u_ = DeclareInputPort<T>("u");
    DeclareDiscreteState(SignalToVectorXd(initial));
    DeclarePeriodicDiscreteUpdate(period, offset, [this](const Context& c, std::span<double> x) {
      StoreSignal(EvalInput(c, u_), x.data());
    });
    y_ = DeclareOutputPort<T>(
        "y", [this](const Context& c, T* y) { *y = LoadSignal<T>(discrete_state(c).data()); },
        Feedthrough::None().TimeInvariant());
  }
  const InputPort<T>& get_input() const { return u_; }
  const OutputPort<T>& get_output() const { return y_; }
  double period() const { return period_; }
  double offset() const { return offset_; }

 private:
  double period_, offset_;
  InputPort<T> u_;
  OutputPort<T> y_;
};

}  // namespace forcesync::primitives
