#pragma once

#include <limits>

#include "systems/framework/leaf_system.h"
#include "systems/primitives/signal_traits.h"

namespace forcesync::primitives {

using systems::Context;
using systems::Feedthrough;
using systems::InputPort;
using systems::LeafSystem;
using systems::OutputPort;

/// y = k·u, elementwise.
///
///        ┌──────┐
///   u ──▶│ Gain │──▶ y        u, y: T (double or fixed-size Eigen vector) [y unit = k unit · u
///   unit]
///        └──────┘
/// Direct feedthrough u → y; time-invariant (Feedthrough::TimeInvariant(): it reads only u and k,
/// so between events it is re-evaluated only if u can change). No state. Parameter "k" (numeric, in
/// the Context, so sweeps can set it): any finite value; a non-finite k is refused with
/// systems::ParameterError.
template <Signal T>
class Gain final : public LeafSystem {
 public:
  Gain(std::string name, double k) : LeafSystem(std::move(name)) {
    internal::CheckFiniteComponent(internal::BlockLabel("Gain", this->name()), "k", 0, 1, k);
    u_ = DeclareInputPort<T>("u");
    k_ = DeclareNumericParameter("k", k, std::numeric_limits<double>::lowest(),
                                 std::numeric_limits<double>::max());
    y_ = DeclareOutputPort<T>(
        "y", [this](const Context& c, T* y) { *y = parameter(c, k_) * EvalInput(c, u_); },
        Feedthrough::All().TimeInvariant());
  }
  const InputPort<T>& get_input() const { return u_; }
  const OutputPort<T>& get_output() const { return y_; }

 private:
  InputPort<T> u_;
  OutputPort<T> y_;
  int k_;
};

}  // namespace forcesync::primitives
