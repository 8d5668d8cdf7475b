#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "control/intention_estimate.h"

namespace forcesync::control {

/// Which sign the ĉ_h law of (18) has (docs/stability_analysis.md, "Lyapunov monitors").
enum class CHatLaw {
  /// The paper's dĉ_h/dt = −γ ẋ f. It does not cancel the −c̃_h ẋ of (17): V̇1 keeps −2 c̃_h ẋ f.
  kPaper,
  /// dĉ_h/dt = +γ ẋ f, the gradient law of (17) (its regressor for ĉ_h is −ẋ): with the true
  /// k-parameters read as −k1/k_h, −k2/k_h, (28) then holds exactly in continuous time with
  /// perfect tracking.
  kCorrected,
};

/// "paper" | "corrected".
std::string_view CHatLawName(CHatLaw law);
/// The inverse of CHatLawName; std::invalid_argument naming `key` and the allowed values.
CHatLaw ParseCHatLaw(std::string_view key, std::string_view text);

/// How the laws' rate gains γ are read (docs/wrist_experiment.md §6): the continuous-time gain of
/// dθ̂/dt = −γ Y f, stepped by forward Euler (θ̂ ← θ̂ − dt γ Y f), or the step of each controller
/// tick (θ̂ ← θ̂ − γ Y f, the continuous gain γ/dt). It applies to every update with a dt in it:
/// x̂_h of (18), the weights of (21) and ĉ_h, k̂1, k̂2 of (18) in all three laws; the learning
/// memory of (20) is a per-sample update in both readings (x̂_h(t) = x̂_h(t − T) − γ f), and the
/// σ-modification's leak stays a rate [1/s].
enum class GammaReading {
  kContinuous,  ///< the reading of the arm's reproduction (Section 5.1)
  kPerTick,     ///< the reading in which the experiment's claims (Section 5.2) can hold
};

/// "continuous" | "per-tick".
std::string_view GammaReadingName(GammaReading reading);

/// How an intention estimator (AdaptiveEstimator, LearningEstimator, RbfEstimator) and the rest
/// position (RestPosition) modify the paper's laws. The defaults are the paper's laws, bit for bit
/// (every option off takes the unmodified arithmetic). Each option, what it does to the proofs and
/// what it costs: docs/stability_analysis.md, "Robust variants of the laws".
///
/// - c_h_law: the sign of the ĉ_h law (above).
/// - gamma_reading: how γ is read (above); like c_h_law a reading of the paper, not a variant.
/// - boundary_layer φ [N] ≥ 0: sgn(f) → sat(f/φ) wherever the laws switch on the sign of f:
///   x_δ = (k̂1 |x| + k̂2 |ẋ|) sat(f/φ) in (16) (sgn(x f) x = |x| sgn(f)), the k̂ updates of (18)
///   with the same regressors, and −sat(f/φ) ε in (21). 0 = sgn (the paper).
/// - dead_zone d [N] ≥ 0: the laws adapt on D(f) = sgn(f) max(|f| − d, 0) instead of f (x̂_h, the
///   memory of (20), the weights of (21), ĉ_h, k̂1, k̂2); the rest position (15) still uses f.
///   0 = off.
/// - sigma σ [1/s] ≥ 0: σ-modification, every estimate leaks towards its initial value (the
/// a-priori
///   guess) at rate σ: dθ̂/dt = law − σ (θ̂ − θ̂(0)); in the learning law (20) the memory forgets
///   σT of its distance to the start position per period (x̂_h(t) = x̂_h(t−T) − σT (x̂_h(t−T) −
///   x_start) − γ D(f)), so σT ≤ 1 is required there. 0 = off.
/// - c_h_hat_max [s], k1_hat_max [-], k2_hat_max [s] > 0: projection of ĉ_h, k̂1, k̂2 onto the box
///   |·| ≤ max after each update. Projection onto a convex set that contains the true values never
///   increases V (the proofs survive it). +inf = off.
struct IntentionLawOptions {
  CHatLaw c_h_law = CHatLaw::kPaper;
  GammaReading gamma_reading = GammaReading::kContinuous;
  double boundary_layer = 0.0;
  double dead_zone = 0.0;
  double sigma = 0.0;
  double c_h_hat_max = std::numeric_limits<double>::infinity();
  double k1_hat_max = std::numeric_limits<double>::infinity();
  double k2_hat_max = std::numeric_limits<double>::infinity();

  /// Whether every option is off (the paper's laws; in either reading of γ).
  bool IsPaper() const;
  /// The factor of γ in one tick's update of a rate law: dt (continuous reading) or 1 (per tick).
  double RateStep(double dt) const { return gamma_reading == GammaReading::kPerTick ? 1.0 : dt; }
  /// The continuous-time gain that γ is in this reading: γ, or γ/dt per tick.
  double ContinuousGain(double gamma, double dt) const { return gamma * RateStep(dt) / dt; }
  /// Throws systems::ParameterError naming `who`, the option, the value and the allowed range.
  void Validate(const std::string& who) const;
};

/// sgn(f) for φ = 0 (sgn(0) = 0), else sat(f/φ) = clamp(f/φ, −1, 1).
inline double SmoothSign(double f, double phi) {
  return phi == 0.0 ? Sgn(f) : std::clamp(f / phi, -1.0, 1.0);
}

/// D(f) = sgn(f) max(|f| − d, 0); exactly f for d = 0.
inline double DeadZone(double f, double d) {
  if (d == 0.0) return f;
  return std::abs(f) <= d ? 0.0 : f - std::copysign(d, f);
}

/// x_δ of (16), k̂1 sgn(x f) x + k̂2 sgn(ẋ f) ẋ, with the boundary layer φ (φ = 0: the paper's
/// arithmetic, bit for bit).
inline double RobustTerm(const IntentionEstimate& e, double f, double x, double xdot, double phi) {
  if (phi == 0.0) return e.k1_hat * Sgn(x * f) * x + e.k2_hat * Sgn(xdot * f) * xdot;
  return (e.k1_hat * std::abs(x) + e.k2_hat * std::abs(xdot)) * SmoothSign(f, phi);
}

/// One forward-Euler step of the ĉ_h, k̂1, k̂2 laws of (18) with the options (recipe §4 stage 2):
/// with g = dt·γ (per tick: g = γ, GammaReading), f_a = D(f) and s = sat(f/φ),
///   ĉ_h ← ĉ_h ∓ g ẋ f_a   (− for CHatLaw::kPaper, + for kCorrected),
///   k̂1 ← k̂1 − g sgn(x f) x f_a  (φ = 0)  or  k̂1 − g |x| s f_a  (φ > 0), likewise k̂2 with ẋ,
/// then the leak −dt σ (θ̂ − θ̂(0)) on the pre-update values and the projection onto the box.
/// `e` points at (ĉ_h, k̂1, k̂2) in a block's discrete state, `initial` at their initial values.
/// With every option off this is StepAuxiliaryEstimates, bit for bit.
inline void StepAuxiliaryEstimates(double dt, double gamma, double f, double x, double xdot,
                                   const IntentionLawOptions& o, const double* initial, double* e) {
  const double dt_gamma = o.RateStep(dt) * gamma;
  const double fa = DeadZone(f, o.dead_zone);
  const double leak[3] = {o.sigma * dt * (e[0] - initial[0]), o.sigma * dt * (e[1] - initial[1]),
                          o.sigma * dt * (e[2] - initial[2])};
  if (o.c_h_law == CHatLaw::kPaper)
    e[0] -= dt_gamma * xdot * fa;
  else
    e[0] += dt_gamma * xdot * fa;
  if (o.boundary_layer == 0.0) {
    e[1] -= dt_gamma * Sgn(x * f) * x * fa;
    e[2] -= dt_gamma * Sgn(xdot * f) * xdot * fa;
  } else {
    const double s = SmoothSign(f, o.boundary_layer);
    e[1] -= dt_gamma * std::abs(x) * s * fa;
    e[2] -= dt_gamma * std::abs(xdot) * s * fa;
  }
  if (o.sigma != 0.0)
    for (int i = 0; i < 3; ++i) e[i] -= leak[i];
  const double bound[3] = {o.c_h_hat_max, o.k1_hat_max, o.k2_hat_max};
  for (int i = 0; i < 3; ++i)
    if (bound[i] < std::numeric_limits<double>::infinity())
      e[i] = std::clamp(e[i], -bound[i], bound[i]);
}

}  // namespace forcesync::control
