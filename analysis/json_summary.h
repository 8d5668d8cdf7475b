#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "analysis/force_metrics.h"
#include "analysis/l2_norm_monitor.h"
#include "analysis/lyapunov_monitor.h"

namespace forcesync::analysis {

/// JSON views of the analysis results, for machine-readable run summaries (sweeps, CI checks).
/// Keys are the C++ member names; units are those documented on the source types (N, s, N·s^½).
/// JSON has no infinity or NaN: a non-finite number is written as null (e.g. time_below of a force
/// that never settles, with "settles": false beside it).
/// `v`, or null when it is not finite (JSON has neither NaN nor infinity): the one conversion of
/// every summary.
nlohmann::json FiniteJson(double v);

class JsonSummary {
 public:
  static nlohmann::json ToJson(const ForceMetrics& metrics);
  static nlohmann::json ToJson(const L2NormMonitor& monitor);
  /// Without the recorded (t, V) samples unless `with_samples`.
  static nlohmann::json ToJson(const LyapunovMonitor& monitor, bool with_samples = false);
  /// Writes `json` pretty-printed (2-space indent) to `path` atomically; std::runtime_error names
  /// the path on failure.
  static void WriteTo(const nlohmann::json& json, const std::filesystem::path& path);
};

}  // namespace forcesync::analysis
