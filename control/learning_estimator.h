#pragma once

#include <string>

#include "control/intention_estimate.h"
#include "control/intention_law_options.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// How LearningEstimator fills the first period, where the law (20) would need x̂_h(t − T) for
/// t < T (docs/equations.md §8: taken literally, with x̂_h = 0, it commands the arm towards its
/// base).
enum class LearningSeed {
  /// The recipe (docs/controller_recipe.md §4 stage 2): seed_k = x_start − f'_k, the impedance
  /// baseline's command. Output x̂_{h,k} = seed_k, store seed_k − γ f_k, so the first iteration is
  /// impedance control (up to the ĉ_h ẋ and x_δ terms of (15)).
  kImpedance,
  /// x̂_h(t − T) := x_start: output and store x_start − γ f_k.
  kConstant,
  /// The literal paper, x̂_h(t − T) := 0: output and store −γ f_k. Only for studying that failure.
  kZero,
};

/// Intention estimator for a periodic intention of known period T, the learning law (20):
///
///     x̂_h(t) = x̂_h(t − T) − γ f(t),
///
/// with ĉ_h, k̂1, k̂2 updated by (18) as in AdaptiveEstimator. Discrete at the controller period
/// dt (default 1 ms, offset 0); T must be a whole number N = T/dt ≥ 1 of ticks. The memory holds
/// the last N values of x̂_h, slot m[k mod N] (docs/controller_recipe.md §4 stage 2):
///
///     k < N (first period, LearningSeed::kImpedance):
///            output x̂_{h,k} = x_start − f'_k,     store m[k] = x̂_{h,k} − γ f_k;
///     k ≥ N: output x̂_{h,k} = m[k mod N] − γ f_k,  store m[k mod N] = x̂_{h,k}.
///
/// x̂_h is algebraic in the tick-k force (it uses f_k); ĉ_h, k̂1, k̂2 are output pre-update and
/// stepped by forward Euler (recipe §3). All computed in the tick's update and held.
///
///               ┌───────────────────┐
///   f ─────────▶│                   │
///   x ─────────▶│ LearningEstimator │──▶ estimate   IntentionEstimate
///   xdot ──────▶│       (20)        │               (x̂_h [m], ĉ_h [s], k̂1 [-], k̂2 [s])
///   f_filtered ▶│                   │
///               └───────────────────┘
///
/// Inputs: f double [N], x double [m], xdot double [m/s] (sampled; MeasurementSampler);
/// f_filtered double [m] (f'_k, ImpedanceFilter's "f_filtered"; read only in the first period by
/// the kImpedance seed, but it must be connected).
/// Output: computed at the tick and held (Feedthrough::None().TimeInvariant()).
/// Parameters: numeric "gamma" γ in (0, 1e12] (the same gain in (20) and (18), as in the paper; λ
/// of its proof); structural: T [s] (> 0, a whole multiple of dt, else refused), the initial
/// estimate (x_h_hat = x_start, the seed's base position [m]; the initial ĉ_h, k̂1, k̂2), the
/// seed, period dt > 0 [s], and the law options (IntentionLawOptions; off by default = the paper's
/// law bit for bit): the dead zone acts on the f of (20) and (18); σ makes (20) forget σT of the
/// memory's distance to x_start per period (σT ≤ 1, else refused) and leaks ĉ_h, k̂1, k̂2.
/// Discrete state (3 + N): "c_h_hat", "k1_hat", "k2_hat" for the next tick, then the memory
/// "memory[0]".."memory[N−1]". The tick number k is the time over dt (the block ticks at k·dt), so
/// the slot k mod N and whether the first period is running are not state.
/// Cache (4): the estimate of the last tick, which the output holds.
class LearningEstimator final : public systems::LeafSystem {
 public:
  static constexpr int kMemoryBegin = 3;

  LearningEstimator(std::string name, double gamma, double learning_period,
                    const IntentionEstimate& initial, LearningSeed seed = LearningSeed::kImpedance,
                    double period = 1e-3, const IntentionLawOptions& law = {});

  const systems::InputPort<double>& get_force_input() const { return f_; }
  const systems::InputPort<double>& get_x_input() const { return x_; }
  const systems::InputPort<double>& get_xdot_input() const { return xd_; }
  const systems::InputPort<double>& get_filtered_force_input() const { return fp_; }
  const systems::OutputPort<IntentionEstimate>& get_estimate_output() const { return estimate_; }
  double period() const { return period_; }
  /// N = T/dt, the number of ticks in one learning period.
  int memory_length() const { return n_; }
  const IntentionLawOptions& law() const { return law_; }

 private:
  void Update(const systems::Context& context, std::span<double> state) const;
  void CalcEstimate(const systems::Context& context, IntentionEstimate* estimate) const;

  double period_;
  int n_;
  double x_start_;
  LearningSeed seed_;
  IntentionLawOptions law_;
  double initial_aux_[3];
  int gamma_;
  systems::InputPort<double> f_, x_, xd_, fp_;
  systems::OutputPort<IntentionEstimate> estimate_;
};

}  // namespace forcesync::control
