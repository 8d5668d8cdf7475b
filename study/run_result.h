#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/force_metrics.h"
#include "diagrams/rig_config.h"
#include "diagrams/stability_report.h"
#include "study/live_run.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulation_status.h"
#include "systems/simulation/simulator_stats.h"

namespace forcesync::study {

/// One figure of a run besides those of its interaction force: the arm's largest joint tracking
/// error, the wrist's largest motor current, … (RigDefinition::Metrics). `key` is its name in
/// summary.json's metrics and the sweep table's columns.
struct RunMetric {
  std::string key;    ///< "max_joint_error"
  double value = 0;   ///< NaN where the run has no data for it
  std::string unit;   ///< "rad"
  std::string label;  ///< "max joint error" (reports)
};

/// The statement of Theorem 1 watched along every point-to-point run of a law registered with it
/// (the adaptive law): V1 = θ̃ᵀθ̃/(2γ) must satisfy dV1/dt ≤ −f²/k_h (28), hence ∫ f² dt ≤ k_h V1(0)
/// (f ∈ L2). It is the paper reading's plain inequality of diagrams::StabilityMonitors, summarised
/// for summary.json's stability.theorem1 and the sweeps' verdicts. The theorem assumes continuous
/// time and perfect tracking; with the 1 kHz sampled controller, the reference shaper's lag and the
/// inner loop's error (Lemma 2) the per-interval inequality fails (recorded as violations, not
/// fatal; on the arm at the paper's values on all 15000 tick intervals, and the integrated form by
/// up to 0.020), while the integral bound holds: V1 falls from 0.148 to 0.037 and ∫ f² dt = 6.56
/// ≤ k_h V1(0) = 7.42.
struct Theorem1Check {
  bool checked = false;    ///< false for the other scenarios and laws
  double v_initial = 0.0;  ///< V1 at the first tick
  double v_final = 0.0;    ///< V1 at the last tick
  /// Tick intervals [t_k, t_k+1] where V1(t_k+1) − V1(t_k) > −∫ f²/k_h dt + tolerance.
  long violations = 0;
  /// Worst (smallest) margin of the integrated form (negative where V1 fell by less than the
  /// theorem asks).
  double worst_margin = 0.0;
  double force_l2_squared = 0.0;  ///< ∫ f² dt over the checked ticks
  double l2_bound = 0.0;          ///< k_h V1(0)
  bool l2_bound_holds = false;    ///< ∫ f² dt ≤ k_h V1(0)
};

/// Theorem 1's summary from a StabilityMonitors report (checked = false for another theorem).
Theorem1Check Theorem1CheckOf(const diagrams::StabilityReport& report);

/// One run of a rig's loop — simulated (RunLoop) or on the robot (the hardware run): its config,
/// the logged trajectory (the rig's columns), how it ended, the simulator's statistics, the metrics
/// of its interaction force (and the rig's own), and what the monitors found.
struct RunResult {
  std::unique_ptr<diagrams::RigConfig> config;
  systems::SimulationStatus status;
  systems::SimulatorStats stats;
  std::unique_ptr<systems::Logger> trajectory;
  /// analysis::ComputeForceMetrics of the interaction force (its column: the rig's
  /// TrajectoryRoles::force) over the logged rows, threshold metrics.threshold; rms_per_period over
  /// windows of the learning period for the periodic scenario, of the run otherwise.
  analysis::ForceMetrics force;
  /// max |f| over each complete window of the periodic scenario (empty otherwise).
  std::vector<double> peak_per_period;
  double max_abs_estimate = 0.0;  ///< max |x̂_h|, |ĉ_h|, |k̂1|, |k̂2| (and the rig's estimates)
  double final_position = 0.0;    ///< x at the end
  std::vector<RunMetric> metrics;  ///< the rig's own (RigDefinition::Metrics)
  Theorem1Check theorem1;
  /// Every statement of docs/equations.md §5 (monitor.lyapunov; diagrams/stability_monitors.h).
  diagrams::StabilityReport stability;
  /// The parameter changes applied during the run (--set-at, a live client's) and the live
  /// server's counters (--live): summary.json's parameter_changes and live, parameter_changes.csv.
  LiveOutcome live;

  RunResult() = default;
  RunResult(RunResult&&) = default;
  RunResult& operator=(RunResult&&) = default;

  /// The rig metric `key`, or NaN.
  double Metric(std::string_view key) const;
  /// The column `name` of the trajectory, or empty when it has no such column.
  std::vector<double> Column(const std::string& name) const;
  /// max |v| over the columns `names` (those the trajectory has), a NaN winning so that it shows
  /// in a summary; 0 without any.
  double MaxAbsOfColumns(const std::vector<std::string>& names) const;
  /// max |a − b| row by row over the columns `a` and `b` (NaN wins; 0 without them).
  double MaxAbsDifference(const std::string& a, const std::string& b) const;
  bool HasColumn(const std::string& name) const;
  /// At least two logged rows (can be plotted).
  bool plottable() const { return trajectory && trajectory->num_rows() >= 2; }
};

}  // namespace forcesync::study
