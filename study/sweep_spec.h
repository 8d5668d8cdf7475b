#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/yaml_config_reader.h"
#include "study/rig_definition.h"
#include "study/run_verdict.h"

namespace forcesync::study {

/// One axis of a sweep's grid: a config key and the values it takes, in order.
struct SweepAxis {
  std::string key;
  int line = 0;                     ///< where the key is in the sweep file
  std::vector<std::string> values;  ///< as the rig's key table takes them
  std::vector<int> value_lines;     ///< the line of each value (the key's line for a range)
  bool numeric = false;             ///< every value is a number (a range always is)
  std::vector<double> numbers;      ///< the values as numbers when numeric
  bool log_spaced = false;          ///< from a log range (the stability map uses a log axis)
};

/// How a Monte Carlo parameter is drawn.
struct SweepDistribution {
  enum class Kind { kUniform, kLogUniform, kNormal };
  std::string key;
  int line = 0;
  Kind kind = Kind::kUniform;
  double a = 0.0;  ///< uniform/log-uniform: low; normal: mean
  double b = 0.0;  ///< uniform/log-uniform: high; normal: standard deviation
  /// Normal only, optional: draws outside [low, high] are redrawn (a truncated normal).
  std::optional<double> low, high;
};

/// The Monte Carlo part of a sweep: `runs` samples per grid point, each parameter drawn from its
/// distribution with random numbers derived from (seed, sample index, parameter key) only.
struct MonteCarloSpec {
  long runs = 0;  ///< 0 = no Monte Carlo
  std::uint64_t seed = 0;
  std::vector<SweepDistribution> parameters;
  int line = 0;
};

/// The stability map: a heat map over two grid axes (or one), one colour per verdict, the edge
/// between the `stable` verdicts and the others drawn.
struct StabilityMapSpec {
  std::string x_key, y_key;  ///< grid keys; y_key "" for a one-axis map
  std::vector<Verdict> stable = {Verdict::kConverged, Verdict::kBounded};
  int line = 0;
};

/// A parsed sweep file (docs/stability_analysis.md, "Sweep files"):
///
///   name: learning stability map
///   rig: arm                   # the rig the runs are of (default arm; --rig names it otherwise)
///   base:                      # any config keys; nested maps flatten to dotted keys
///     run.scenario: periodic
///   grid:                      # KEY: [v1, v2, …] | {lin: [a, b], count: n} | {log: [a, b], count:
///   n}
///     shaper.omega: {lin: [10, 80], count: 8}
///   monte_carlo:
///     runs: 200
///     seed: 1
///     parameters:              # KEY: {uniform: [lo, hi]} | {log_uniform: [lo, hi]}
///       human.k_h: {uniform: [20, 200]}          #    | {normal: [mean, sd], bounds: [lo, hi]}
///   criteria: {converged_rms: 0.1, tail: 0, force_bound: 1000, state_bound: 1000,
///              sync_tolerance: 0.005}
///   map: {x: shaper.omega, y: controller.period, stable: [converged, bounded]}
///
/// Keys are checked against the rig's key table here (a deprecated spelling such as
/// `controller_period` is accepted, stored under its new name and reported in `warnings`); values
/// are checked by SweepPlan, which applies them.
struct SweepSpec {
  std::string file;
  std::string name;
  /// The rig of every run (`rig:`, or the caller's when the file has none).
  const RigDefinition* rig = nullptr;
  int rig_line = 0;  ///< the line of `rig:` (0: not in the file)
  std::vector<config::YamlItem> base;
  std::vector<SweepAxis> grid;
  MonteCarloSpec monte_carlo;
  /// The verdicts' criteria. converged_rms not given in the file: the rig's own f → 0 threshold,
  /// its monitor.converged_rms after the base keys (arm 0.1 N, wrist 0.01 N m), so that one file
  /// judges either rig in its units (SweepPlan::Make).
  VerdictCriteria criteria;
  bool converged_rms_given = false;
  std::optional<StabilityMapSpec> map;  ///< set explicitly or defaulted to the first grid axes
  /// "FILE:LINE: key 'controller_period' is deprecated: use 'controller.period' (…)", one per
  /// deprecated spelling used; the keys above are stored under their canonical names.
  std::vector<std::string> warnings;
};

/// Reads and checks a sweep file. Throws UsageError "FILE:LINE: …" naming the section and key:
/// unreadable file, YAML syntax, an unknown section, criterion or config key, a key given twice,
/// an empty list or range, a count < 1, a non-numeric range bound or distribution parameter,
/// log bounds ≤ 0, low ≥ high, a standard deviation ≤ 0, map axes that are not grid keys, a
/// sweep with neither grid nor Monte Carlo.
/// `rig` is the rig a file without `rig:` sweeps ("" = arm), and must be the file's if it names
/// one (UsageError otherwise: "FILE:LINE: rig: 'wrist', but --rig arm"). Rigs are looked up in
/// RigRegistry::Global().
SweepSpec ReadSweepSpec(const std::string& file, const std::string& rig = "");
/// The same from text; `file` names it in messages.
SweepSpec ParseSweepSpec(const std::string& text, const std::string& file,
                         const std::string& rig = "");

}  // namespace forcesync::study
