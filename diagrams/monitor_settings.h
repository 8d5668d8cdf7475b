#pragma once

namespace forcesync::diagrams {

/// The Lyapunov monitors of docs/equations.md §5 (diagrams/stability_monitors.h), keys monitor.*.
/// Off by default; `forcesync paper` turns them on.
struct MonitorSettings {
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
  /// "f → 0": RMS of f over the last quarter of the run below this [N or N m], > 0
  /// (monitor.converged_rms; the paper's settling threshold 0.1 N).
  double converged_rms = 0.1;
};

}  // namespace forcesync::diagrams
