#pragma once

#include <cmath>
#include <span>
#include <type_traits>

#include "systems/framework/leaf_system.h"
#include "systems/primitives/signal_traits.h"

namespace forcesync::primitives {

/// A sinusoid, elementwise: y_i(t) = offset_i + amplitude_i · sin(ω_i t + φ_i).
///
///   ┌────────────┐
///   │ SineSource │──▶ y        y: T (double or fixed-size Eigen vector) [unit of amplitude]
///   └────────────┘
/// No inputs (systems::Feedthrough::None()), no state; a cache of the last (t, y).
///
/// Parameters (fixed at construction), each a T (one value per component) or, in the second
/// constructor, one double for all components:
///   amplitude [unit]  finite;   omega ω [rad/s]  finite and ≥ 0;
///   phase φ [rad]     finite;   offset [unit]    finite.
/// Refused otherwise with systems::ParameterError.
template <Signal T>
class SineSource final : public systems::LeafSystem {
 public:
  SineSource(std::string name, const T& amplitude, const T& omega,
             const T& phase = SignalConstant<T>(0.0), const T& offset = SignalConstant<T>(0.0))
      : systems::LeafSystem(std::move(name)),
        amplitude_(amplitude),
        omega_(omega),
        phase_(phase),
        offset_(offset) {
    const std::string label = internal::BlockLabel("SineSource", this->name());
    internal::CheckFiniteSignal(label, "amplitude", amplitude);
    internal::CheckFiniteSignal(label, "omega [rad/s]", omega);
    internal::CheckFiniteSignal(label, "phase [rad]", phase);
    internal::CheckFiniteSignal(label, "offset", offset);
    for (int i = 0; i < kSignalSize<T>; ++i)
      if (Component(omega, i) < 0)
        internal::ThrowParameterError(
            label + ": " + internal::ComponentLabel("omega [rad/s]", i, kSignalSize<T>) + " = " +
            internal::FormatNumber(Component(omega, i)) + " is not allowed; it must be >= 0");
    // Cache: [1 once computed, t, y(t)]. A right-hand side asks for y at the same t more than once
    // (RK4's two midpoint stages), and sin costs more than the look-up.
    DeclareCache(Eigen::VectorXd::Zero(2 + kSignalSize<T>));
    y_ = DeclareOutputPort<T>(
        "y", [this](const systems::Context& c, T* y) { CalcOutput(c, y); },
        systems::Feedthrough::None());
  }
  /// The same amplitude, ω, phase and offset for every component.
  SineSource(std::string name, double amplitude, double omega, double phase = 0.0,
             double offset = 0.0) requires(!std::is_same_v<T, double>)
      : SineSource(std::move(name), SignalConstant<T>(amplitude), SignalConstant<T>(omega),
                   SignalConstant<T>(phase), SignalConstant<T>(offset)) {}

  const systems::OutputPort<T>& get_output() const { return y_; }

 private:
  void CalcOutput(const systems::Context& c, T* y) const {
    const double t = c.time();
    const std::span<double> cache = mutable_cache(c);
    if (cache[0] == 0.0 || cache[1] != t) {
      cache[0] = 1.0;
      cache[1] = t;
      for (int i = 0; i < kSignalSize<T>; ++i)
        cache[2 + i] =
            Component(offset_, i) +
            Component(amplitude_, i) * std::sin(Component(omega_, i) * t + Component(phase_, i));
    }
    for (int i = 0; i < kSignalSize<T>; ++i) Component(*y, i) = cache[2 + i];
  }

  T amplitude_, omega_, phase_, offset_;
  systems::OutputPort<T> y_;
};

}  // namespace forcesync::primitives
