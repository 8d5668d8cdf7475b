#include "analysis/json_summary.h"

#include <cmath>

#include "analysis/atomic_file.h"

namespace forcesync::analysis {
namespace {

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json FiniteArray(const std::vector<double>& values) {
  nlohmann::json a = nlohmann::json::array();
  for (double v : values) a.push_back(Finite(v));
  return a;
}

}  // namespace

nlohmann::json JsonSummary::ToJson(const ForceMetrics& m) {
  return {{"rms", Finite(m.rms)},
          {"peak_abs", Finite(m.peak_abs)},
          {"initial_value", Finite(m.initial_value)},
          {"final_value", Finite(m.final_value)},
          {"final_abs", Finite(m.final_abs)},
          {"time_below", Finite(m.time_below)},
          {"settles", m.settles},
          {"threshold", Finite(m.threshold)},
          {"rms_per_period", FiniteArray(m.rms_per_period)},
          {"l2_norm", Finite(m.l2_norm)},
          {"duration", Finite(m.duration)}};
}

nlohmann::json JsonSummary::ToJson(const L2NormMonitor& m) {
  return {{"name", m.name()},
          {"integral", Finite(m.integral())},
          {"norm", Finite(m.norm())},
          {"bound", Finite(m.bound())},
          {"start_time", Finite(m.start_time())},
          {"last_time", Finite(m.last_time())},
          {"num_samples", m.num_samples()},
          {"exceeded", m.exceeded()},
          {"exceeded_time", Finite(m.exceeded_time())}};
}

nlohmann::json JsonSummary::ToJson(const LyapunovMonitor& m, bool with_samples) {
  nlohmann::json j = {{"name", m.options().name},
                      {"ok", m.ok()},
                      {"violations", m.violations()},
                      {"worst_margin", Finite(m.worst_margin())},
                      {"worst_margin_time", Finite(m.worst_margin_time())},
                      {"first_violation_time", Finite(m.first_violation_time())},
                      {"start_time", Finite(m.start_time())},
                      {"initial_value", Finite(m.initial_value())},
                      {"last_time", Finite(m.last_time())},
                      {"last_value", Finite(m.last_value())},
                      {"supply_integral", Finite(m.supply_integral())},
                      {"num_calls", m.num_calls()},
                      {"absolute_tolerance", m.options().absolute_tolerance},
                      {"relative_tolerance", m.options().relative_tolerance}};
  if (with_samples) {
    j["t"] = FiniteArray(m.recorded_times());
    j["V"] = FiniteArray(m.recorded_values());
  }
  return j;
}

void JsonSummary::WriteTo(const nlohmann::json& json, const std::filesystem::path& path) {
  AtomicFile::Write(path, json.dump(2) + "\n", "JsonSummary");
}

}  // namespace forcesync::analysis
