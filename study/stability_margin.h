#pragma once

#include <Eigen/Core>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diagrams/rig_config.h"
#include "study/rig_hardware.h"
#include "study/stability_boundary_search.h"

namespace forcesync::study {

class RigDefinition;

/// The predicted boundary of one swept parameter on either side of its configured value.
struct ParameterMargin {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  MarginKey swept;      ///< the key and the bracket searched (clipped to what the key allows)
  double value = kNaN;  ///< as configured
  /// The searches over [swept.low, value] and [value, swept.high]; `key` empty where the bracket
  /// has no room on that side (the value at its end).
  BoundarySearchResult below, above;
  std::string note;  ///< why a side was not searched, or what a search said
  /// The predicted boundary nearest to `value` (NaN where neither side has one).
  double Nearest() const;
};

/// The predicted stability margin of a rig's configured loop, `forcesync hardware`'s check
/// before anything moves (docs/running_on_the_robot.md, "The predicted stability margin"): the
/// rig's simulated loop built from the run's controller and world keys, at the rig file's timing
/// or a previous run's measured command latency, linearised about its equilibrium at rest after
/// the point-to-point move (study::LinearizeLoop), and the boundary of each swept parameter
/// (the law's gain, controller.period, impedance.c_d, the rig's own MarginKeys: the wrist's
/// drive.latency) searched by bisection on both sides of its value (FindStabilityBoundary).
/// Stable means a transversal spectral radius of the tick map below 1, about the end of the
/// loop's own run and — when the swept keys differ from the rig's defaults, without a robust
/// variant — about the equilibrium the same loop reaches with them at their defaults (the paper's
/// loop has the same equilibrium whatever its gains and timing; an unstable loop's own run may end
/// on a limit cycle, where its linearisation looks stable); the searches start from that
/// equilibrium.
///
/// Parameters (brackets around the configured value v): the law's gain [v/100, 100 v] and
/// impedance.c_d [v/100, 100 v], controller.period [v/5, 5 v], log bisection to a relative
/// bracket of 5 %, every value about one point (BoundarySearchOptions::settle_off_fixed_point
/// off: a prediction costs about one run); a bracket end the config refuses is moved halfway
/// towards v (up to 8 times).
struct StabilityMargin {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  /// The loop could be linearised; otherwise `not_predicted` says why (the learning law's
  /// memory, a rig without a model, …) and nothing is refused.
  bool predicted = false;
  std::string not_predicted;
  /// Which timing: "rig file" or "measured".
  std::string timing = "rig file";
  std::string latency_file;                       ///< the latency.csv read, or ""
  double latency_p50 = kNaN, latency_p99 = kNaN;  ///< its command latency [s]
  long latency_ticks = 0;                         ///< its rows
  bool stable = false;                            ///< transversal radius < 1
  double transversal_radius = kNaN;               ///< at the configured values
  double fixed_point_distance = kNaN;             ///< of the operating point (LoopLinearization)
  bool at_fixed_point = false;
  std::string diverged;  ///< the model's run to its operating point failed: how ("" if not)
  /// The swept keys that differ from the rig's defaults, at their defaults ("impedance.c_d =
  /// 0.8"): the config whose equilibrium the loop is linearised about too (an unstable loop's own
  /// run may end on a limit cycle, where the map is flat), "" if none differ or it did not settle.
  std::string reference;
  double reference_radius = kNaN;  ///< the transversal radius about that equilibrium
  std::vector<ParameterMargin> parameters;
  std::vector<std::string> notes;  ///< what the prediction changed in the config, one line each
  double seconds = 0.0;            ///< wall time of the prediction

  /// Predicted unstable: a hardware run is refused (unless --allow-unstable).
  bool Refuses() const { return predicted && !stable; }
  /// The refusal in one sentence: the radius, and the first swept parameter with a boundary, its
  /// value and the boundary (or that none reaches a stable value in its bracket).
  std::string Refusal() const;
};

/// The command latency a previous `forcesync hardware` run measured (its latency.csv's
/// command_us column).
struct MeasuredLatency {
  std::string file;  ///< the latency.csv read
  std::string flag;  ///< the flag that named it (for messages)
  long ticks = 0;
  double p50 = 0.0, p99 = 0.0;  ///< [s], nearest-rank quantiles
};

/// Reads `path` (a latency.csv, or the output directory that holds one). Throws UsageError naming
/// `flag` and the file: unreadable, no command_us column, a bad field, no rows
/// (diagrams::ReadCommandLatencies).
MeasuredLatency ReadMeasuredLatency(const std::string& path, const std::string& flag);

/// Predicts the margin of `controller` (a valid config of `rig`), at the rig file's timing, or at
/// the p99 of `latency` when given (RigHardware::SetModelTiming). Throws UsageError naming the
/// latency's flag for a latency the model cannot hold; a loop that cannot be linearised is a
/// result (not_predicted), not an error.
StabilityMargin PredictStabilityMargin(const RigDefinition& rig,
                                       const diagrams::RigConfig& controller,
                                       const MeasuredLatency* latency = nullptr);

/// preflight.json's and summary.json's `stability_margin`.
nlohmann::json StabilityMarginJson(const StabilityMargin& margin);
/// The margin in a few lines for the command's output: the verdict and one line per parameter
/// (each side's boundary and the distance to it, as a ratio and a percentage).
std::vector<std::string> StabilityMarginLines(const StabilityMargin& margin);

}  // namespace forcesync::study
