#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/json_summary.h"
#include "diagrams/rig_config.h"
#include "study/run_result.h"
#include "systems/simulation/logger.h"

namespace forcesync::study {

class RigDefinition;

/// Makes sure `dir` exists (creating it and its parents) and that files can be created in it, by
/// creating and removing a probe file (OutputDirectory::Prepare, which also refuses control
/// characters in the path). Throws UsageError naming the path and the cause. Call it after every
/// other check and before the run, so that a usage error writes nothing.
void PrepareOutputDirectory(const std::filesystem::path& dir);

/// "reached_end", "stopped_by_monitor", "non_finite", "integrator_failure", "block_error",
/// "interrupted", "out_of_memory".
std::string_view OutcomeName(systems::SimulationStatus::Outcome outcome);

using analysis::FiniteJson;

/// The first logged time with |f| < threshold (+inf if none).
double FirstBelowTime(const RigDefinition& rig, const RunResult& result, double threshold);

/// The metrics of a run as JSON (docs/cli.md, "summary.json"), the same names on every rig in the
/// rig's units (metrics.units): the interaction force's (f0, f_end, rms_f, peak_abs_f,
/// settling_time, rms_per_period, peak_per_period, …), max_abs_estimate, final_position, the final
/// values of the estimates, and the rig's own metrics by their keys. Non-finite numbers are null.
nlohmann::json MetricsJson(const RigDefinition& rig, const RunResult& result);
/// Every key of the config with its value (a number when the text is a finite number, else the
/// text).
nlohmann::json ParametersJson(const diagrams::RigConfig& config);
/// {key: value} of `keys`: a finite numeric value as a number, anything else as its text.
nlohmann::json KeyValuesJson(const std::vector<config::KeyInfo>& keys);
/// The simulator's counters, the wall time and the real-time factor (simulated s per wall s).
nlohmann::json StatisticsJson(const RunResult& result, double total_wall_time);
/// {"outcome", "ok", "time", "message", "block", "port"}.
nlohmann::json StatusJson(const systems::SimulationStatus& status);

/// The whole summary.json of one run: tool, rig, command line, scenario, controller, duration,
/// status, metrics, parameters, changed parameters, statistics, stability (theorem1 when watched,
/// lyapunov with monitor.lyapunov).
nlohmann::json RunSummaryJson(const RigDefinition& rig, const RunResult& result,
                              double total_wall_time, const std::vector<std::string>& command_line);

/// Writes the Logger's CSV to `path` atomically (streamed to a unique temporary beside it, then
/// renamed); std::runtime_error naming the path on failure (nothing left behind).
void WriteLoggerCsv(const systems::Logger& log, const std::filesystem::path& path);

/// printf-style formatting into a std::string.
std::string Printf(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace forcesync::study
