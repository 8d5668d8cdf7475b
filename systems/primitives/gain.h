#pragma once

#include <limits>

#include "systems/framework/leaf_system.h"
#include "systems/primitives/signal_traits.h"

namespace forcesync::primitives {

/// y = k·u, elementwise.
///
///        ┌──────┐
///   u ──▶│ Gain │──▶ y        u, y: T (double or fixed-size Eigen vector)
///        └──────┘             [unit of y = unit of k · unit of u]
/// Direct feedthrough u → y; time-invariant (systems::Feedthrough::TimeInvariant(): it reads only u
/// and k, so between events it is re-evaluated only if u can change). No state. Parameter "k"
/// (numeric, in the systems::Context, so sweeps can set it): any finite value; a non-finite k is
/// refused with systems::ParameterError.
template <Signal T>
class Gain final : public systems::LeafSystem {
 public:
  Gain(std::string name, double k) : systems::LeafSystem(std::move(name)) {
    internal::CheckFiniteComponent(internal::BlockLabel("Gain", this->name()), "k", 0, 1, k);
    u_ = DeclareInputPort<T>("u");
    k_ = DeclareNumericParameter("k", k, std::numeric_limits<double>::lowest(),
                                 std::numeric_limits<double>::max(), "(unit of y)/(unit of u)");
    // y = k u reads k algebraically: a change is ramped so that y does not jump.
    DeclareParameterRamp(k_, systems::kBumplessRampTime);
    y_ = DeclareOutputPort<T>(
        "y", [this](const systems::Context& c, T* y) { *y = parameter(c, k_) * EvalInput(c, u_); },
        systems::Feedthrough::All().TimeInvariant());
  }
  const systems::InputPort<T>& get_input() const { return u_; }
  const systems::OutputPort<T>& get_output() const { return y_; }

 private:
  systems::InputPort<T> u_;
  systems::OutputPort<T> y_;
  int k_;
};

}  // namespace forcesync::primitives
