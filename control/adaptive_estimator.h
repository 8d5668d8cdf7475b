#pragma once

#include <string>

#include "control/intention_estimate.h"
#include "control/intention_law_options.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// Intention estimator for a constant intention (point-to-point), the adaptive law (18):
///
///     dx̂_h/dt = −γ f,   dĉ_h/dt = −γ ẋ f,
///     dk̂1/dt = −γ sgn(x f) x f,   dk̂2/dt = −γ sgn(ẋ f) ẋ f.
///
/// Discrete at the controller period dt (default 1 ms, offset 0), forward Euler
/// (docs/controller_recipe.md §3, §4 stage 2): at tick k the output is the pre-update estimate
/// θ̂_k, then θ̂_{k+1} = θ̂_k + dt · (law at θ̂_k and the tick-k samples f_k, x_k, ẋ_k).
///
///           ┌───────────────────┐
///   f ─────▶│                   │
///   x ─────▶│ AdaptiveEstimator │──▶ estimate   IntentionEstimate
///   xdot ──▶│       (18)        │               (x̂_h [m], ĉ_h [s], k̂1 [-], k̂2 [s])
///           └───────────────────┘
///
/// Inputs: f double [N] (sampled, paper's sign), x double [m], xdot double [m/s] (the sampled tip
/// coordinate along the human's axis): MeasurementSampler's "f", "x", "xdot".
/// Output: shows the discrete state (Feedthrough::None().TimeInvariant()), held over a tick.
/// Parameters: numeric "gamma" γ [m/(N s)] in (0, 1e12]; structural: the initial estimate (the
/// recipe's x̂_h(0) = x_start = 0.2 m, ĉ_h = k̂1 = k̂2 = 0; finite), period dt > 0 [s], and the law
/// options (IntentionLawOptions: the ĉ_h sign, boundary layer, dead zone on f — also on the x̂_h
/// law —, σ-modification towards the initial estimate, projection; all off by default, which is
/// the paper's law bit for bit).
/// Discrete state (4): θ̂ = (x_h_hat, c_h_hat, k1_hat, k2_hat), the estimate for the next tick.
/// Cache (4): the estimate θ̂_k of the last tick, which the output holds.
class AdaptiveEstimator final : public systems::LeafSystem {
 public:
  AdaptiveEstimator(std::string name, double gamma, const IntentionEstimate& initial,
                    double period = 1e-3, const IntentionLawOptions& law = {});

  const systems::InputPort<double>& get_force_input() const { return f_; }
  const systems::InputPort<double>& get_x_input() const { return x_; }
  const systems::InputPort<double>& get_xdot_input() const { return xd_; }
  const systems::OutputPort<IntentionEstimate>& get_estimate_output() const { return estimate_; }
  double period() const { return period_; }
  const IntentionLawOptions& law() const { return law_; }

 private:
  void Update(const systems::Context& context, std::span<double> theta) const;
  void CalcEstimate(const systems::Context& context, IntentionEstimate* estimate) const;

  double period_;
  IntentionLawOptions law_;
  IntentionEstimate initial_;
  int gamma_;
  systems::InputPort<double> f_, x_, xd_;
  systems::OutputPort<IntentionEstimate> estimate_;
};

}  // namespace forcesync::control
