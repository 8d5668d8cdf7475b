#pragma once

#include <limits>
#include <string>
#include <vector>

#include "diagrams/config_keys.h"
#include "control/adaptive_inner_loop.h"
#include "control/intention_law_options.h"

namespace forcesync::diagrams {

/// The stability-analysis settings of a loop (issue 9, docs/stability_analysis.md): which reading
/// of the laws runs and its robust variants, the Lyapunov monitors, and a human who adapts. Every
/// default is the paper's loop unchanged (monitors off: `forcesync paper` turns them on).
/// PaperLoopConfig holds one (`stability`); its keys are appended to the config's key table by
/// AppendStabilityKeys. Units SI.
struct StabilitySettings {
  /// The laws: the ĉ_h sign and the robust variants of (7), (16), (18), (20), (21).
  struct Laws {
    /// Options of the estimators and the rest position (keys estimator.c_h_law, robust.*).
    control::IntentionLawOptions estimator;
    /// σ-modification of the inner loop's (7) [1/s] ≥ 0 (robust.inner_sigma; 0 = off).
    double inner_sigma = 0.0;
    /// Projection of Υ̂ onto |Υ̂_i| ≤ max, > 0 (robust.inner_upsilon_max; inf = off).
    double inner_upsilon_max = std::numeric_limits<double>::infinity();

    /// The inner loop's σ and projection into `options`.
    void ApplyTo(control::AdaptiveInnerLoopOptions* options) const;
  };

  /// The Lyapunov monitors of docs/equations.md §5 (diagrams/stability_monitors.h).
  struct Monitors {
    bool lyapunov = false;  ///< watch every statement along the run (monitor.lyapunov)
    /// Stop the run at the first tick interval that breaks the corrected reading of the law's
    /// theorem in Lemma 2's form (monitor.stop); the stop is recorded as the run's outcome.
    bool stop = false;
    /// Tolerance of each tick interval's inequality, relative to the interval's terms
    /// (tol = atol + rtol (|ΔV| + ∫|w| dt), atol = 1e-15 in the units of V), ≥ 0
    /// (monitor.tolerance).
    double tolerance = 1e-6;
    /// "Every state bounded": |x| < state_bound over the dynamic state, > 0 (monitor.state_bound).
    double state_bound = 1e3;
    /// "f → 0": RMS of f over the last quarter of the run below this [N], > 0
    /// (monitor.converged_rms; the paper's settling threshold 0.1 N).
    double converged_rms = 0.1;
  };

  /// A human who adapts (plants::AdaptingIntention): x_h moves towards the robot's position at
  /// `rate` [1/s] ≥ 0 (time constant 1/rate) on top of the scenario's intention
  /// (human.adaptation_rate; 0 = the paper's fixed intention).
  struct AdaptingHuman {
    double rate = 0.0;
    bool enabled() const { return rate > 0.0; }
  };

  Laws laws;
  Monitors monitors;
  AdaptingHuman adapting_human;

  /// Throws std::invalid_argument "<key> = <value> is out of range; allowed: …".
  void Validate() const;
};

/// Appends the keys of `Config::stability` (a StabilitySettings) to a config's key table:
/// estimator.c_h_law, robust.boundary_layer, robust.dead_zone, robust.estimator_sigma,
/// robust.c_h_hat_max, robust.k1_hat_max, robust.k2_hat_max, robust.inner_sigma,
/// robust.inner_upsilon_max, monitor.lyapunov, monitor.stop, monitor.tolerance,
/// monitor.state_bound, monitor.converged_rms, human.adaptation_rate.
template <class Config>
void AppendStabilityKeys(std::vector<config_keys::Entry<Config>>* table) {
  using config_keys::Interval;
  using config_keys::kAllControllers;
  using config_keys::kEstimatorControllers;
  auto number = [table](const char* key, const char* help, Interval allowed,
                        config_keys::ControllerSet used_by, auto get) {
    table->push_back(
        config_keys::NumberAt<Config>(key, help, get).Allowed(std::move(allowed)).For(used_by));
  };
  auto flag = [table](const char* key, const char* help, bool StabilitySettings::Monitors::*m) {
    table->push_back(config_keys::Entry<Config>{
        key, help,
        [m](const Config& c) { return std::string(c.stability.monitors.*m ? "true" : "false"); },
        [m](Config& c, std::string_view k, std::string_view v) {
          c.stability.monitors.*m = config_keys::ParseBool(k, v);
        }}.Allowed(std::string("true | false")));
  };
  auto bound = [](const char* unit) {  // > 0, +inf = off
    Interval i = config_keys::Positive(unit);
    i.allow_inf_hi = true;
    return i;
  };
  table->push_back(config_keys::Entry<Config>{
      "estimator.c_h_law",
      "sign of the c_h law of (18): paper (dc/dt = -gamma xdot f) or corrected (+gamma xdot f)",
      [](const Config& c) {
        return std::string(control::CHatLawName(c.stability.laws.estimator.c_h_law));
      },
      [](Config& c, std::string_view k, std::string_view v) {
        c.stability.laws.estimator.c_h_law = control::ParseCHatLaw(k, v);
      }}.Allowed(std::string("paper | corrected"))
                       .For(kEstimatorControllers));
  number("robust.boundary_layer",
         "boundary layer phi [N]: sat(f/phi) for sgn(f) in (16), (18), (21); 0 = sgn",
         config_keys::NonNegative("N"), kEstimatorControllers,
         [](Config& c) -> double& { return c.stability.laws.estimator.boundary_layer; });
  number("robust.dead_zone", "dead zone d [N] on f in the estimator laws; 0 = off",
         config_keys::NonNegative("N"), kEstimatorControllers,
         [](Config& c) -> double& { return c.stability.laws.estimator.dead_zone; });
  number("robust.estimator_sigma",
         "sigma-modification [1/s] of the estimators (leak to the initial estimate); 0 = off",
         config_keys::NonNegative("1/s"), kEstimatorControllers,
         [](Config& c) -> double& { return c.stability.laws.estimator.sigma; });
  number("robust.c_h_hat_max", "projection |c_h_hat| <= max [s]; inf = off", bound("s"),
         kEstimatorControllers,
         [](Config& c) -> double& { return c.stability.laws.estimator.c_h_hat_max; });
  number("robust.k1_hat_max", "projection |k1_hat| <= max; inf = off", bound(""),
         kEstimatorControllers,
         [](Config& c) -> double& { return c.stability.laws.estimator.k1_hat_max; });
  number("robust.k2_hat_max", "projection |k2_hat| <= max [s]; inf = off", bound("s"),
         kEstimatorControllers,
         [](Config& c) -> double& { return c.stability.laws.estimator.k2_hat_max; });
  number("robust.inner_sigma", "sigma-modification [1/s] of the inner loop's (7); 0 = off",
         config_keys::NonNegative("1/s"), kAllControllers,
         [](Config& c) -> double& { return c.stability.laws.inner_sigma; });
  number("robust.inner_upsilon_max", "projection |upsilon_hat_i| <= max in (7); inf = off",
         bound(""), kAllControllers,
         [](Config& c) -> double& { return c.stability.laws.inner_upsilon_max; });
  flag("monitor.lyapunov", "watch Theorems 1-3 and Lemma 2 along the run",
       &StabilitySettings::Monitors::lyapunov);
  flag("monitor.stop", "stop the run when the corrected Lemma 2 inequality breaks",
       &StabilitySettings::Monitors::stop);
  number("monitor.tolerance", "relative tolerance of each tick interval's inequality",
         config_keys::NonNegative(), kAllControllers,
         [](Config& c) -> double& { return c.stability.monitors.tolerance; });
  number("monitor.state_bound", "bound of |state| for 'every state bounded'",
         config_keys::Positive(), kAllControllers,
         [](Config& c) -> double& { return c.stability.monitors.state_bound; });
  number("monitor.converged_rms", "f -> 0: RMS of f over the last quarter below this [N]",
         config_keys::Positive("N"), kAllControllers,
         [](Config& c) -> double& { return c.stability.monitors.converged_rms; });
  number("human.adaptation_rate",
         "rate [1/s] at which the intention x_h moves towards the robot; 0 = fixed intention",
         config_keys::Closed(0.0, 1e12, "1/s"), kAllControllers,
         [](Config& c) -> double& { return c.stability.adapting_human.rate; });
}

}  // namespace forcesync::diagrams
