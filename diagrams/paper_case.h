#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "analysis/force_metrics.h"
#include "diagrams/paper_loop_config.h"
#include "diagrams/progress_callback.h"
#include "diagrams/stability_report.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulation_status.h"
#include "systems/simulation/simulator_stats.h"

namespace forcesync::diagrams {

/// Theorem 1 watched along a point-to-point run with the adaptive law (18): V1 = θ̃ᵀθ̃/(2γ) with
/// θ = [x_h, c_h/k_h, k1/k_h, k2/k_h] (known in simulation; the paper's reading of the signs) must
/// satisfy dV1/dt ≤ −f²/k_h (28), hence ∫ f² dt ≤ k_h V1(0) (f ∈ L2). It is the paper reading's
/// plain inequality of StabilityMonitors (the one implementation of docs/equations.md §5; see
/// Theorem1CheckOf), summarised for summary.json's stability.theorem1. The theorem assumes
/// continuous time and perfect tracking; with the 1 kHz sampled controller, the reference shaper's
/// lag and the inner loop's error (Lemma 2) the per-interval inequality fails (recorded as
/// violations, not fatal; at the paper's values on all 15000 tick intervals, and the integrated
/// form by up to 0.020), while the integral bound holds: V1 falls from 0.148 to 0.037 and
/// ∫ f² dt = 6.56 ≤ k_h V1(0) = 7.42.
struct Theorem1Check {
  bool checked = false;    ///< false for the other scenarios/controllers
  double v_initial = 0.0;  ///< V1 at the first tick
  double v_final = 0.0;    ///< V1 at the last tick
  /// Tick intervals [t_k, t_k+1] where V1(t_k+1) − V1(t_k) > −∫ f²/k_h dt + tolerance.
  long violations = 0;
  /// Worst (smallest) margin of the integrated form, min over the ticks of
  /// (−∫ f²/k_h dt − (V1(t) − V1(t_0))); negative where V1 fell by less than the theorem asks.
  double worst_margin = 0.0;
  double force_l2_squared = 0.0;  ///< ∫ f² dt [N² s] over the checked ticks
  double l2_bound = 0.0;          ///< k_h V1(0) [N² s]
  bool l2_bound_holds = false;    ///< ∫ f² dt ≤ k_h V1(0)
};

/// Theorem 1's summary from a StabilityMonitors report of an adaptive run (checked = false for a
/// report of another law).
Theorem1Check Theorem1CheckOf(const StabilityReport& report);

/// The outcome of one run of the paper's loop: the logged trajectory (PaperLoop's columns), how the
/// run ended, the simulator's statistics and the metrics of docs/equations.md §8.
struct PaperCaseResult {
  PaperLoopConfig config;
  systems::SimulationStatus status;
  systems::SimulatorStats stats;
  std::unique_ptr<systems::Logger> trajectory;
  /// Metrics of f [N] over the logged samples (threshold 0.1 N; windows of the learning period T
  /// for the periodic scenario, of the run for the others).
  analysis::ForceMetrics force;
  double max_joint_error = 0.0;   ///< max |e1|, |e2| [rad] over the run
  double max_abs_estimate = 0.0;  ///< max |x̂_h|, |ĉ_h|, |k̂1|, |k̂2|, |Υ̂_i| over the run
  double final_x = 0.0;           ///< tip x at the end [m]
  Theorem1Check theorem1;
  /// Every statement of docs/equations.md §5 (monitor.lyapunov; stability_monitors.h).
  StabilityReport stability;
};

/// Builds the loop of `config`, simulates it for config.EffectiveDuration() and computes the
/// metrics. A run that ends early (NaN, integrator failure, a block error, out of memory, a stop
/// request) still returns what was logged, with `status` saying why; metrics are then computed
/// over what exists. `stop`, if given, is the simulator's stop request (SimulatorConfig::
/// stop_request): setting it ends the run at the next controller tick with kInterrupted.
PaperCaseResult RunPaperCase(const PaperLoopConfig& config, const ProgressCallback& progress = {},
                             const std::atomic<bool>* stop = nullptr);

}  // namespace forcesync::diagrams
