#include "analysis/json_summary.h"

#include <cmath>

#include "analysis/atomic_file.h"

namespace forcesync::analysis {

nlohmann::json FiniteJson(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

namespace {

nlohmann::json FiniteArray(const std::vector<double>& values) {
  nlohmann::json a = nlohmann::json::array();
  for (double v : values) a.push_back(FiniteJson(v));
  return a;
}

}  // namespace

nlohmann::json JsonSummary::ToJson(const ForceMetrics& m) {
  return {{"rms", FiniteJson(m.rms)},
          {"peak_abs", FiniteJson(m.peak_abs)},
          {"initial_value", FiniteJson(m.initial_value)},
          {"final_value", FiniteJson(m.final_value)},
          {"final_abs", FiniteJson(m.final_abs)},
          {"time_below", FiniteJson(m.time_below)},
          {"settles", m.settles},
          {"threshold", FiniteJson(m.threshold)},
          {"rms_per_period", FiniteArray(m.rms_per_period)},
          {"l2_norm", FiniteJson(m.l2_norm)},
          {"duration", FiniteJson(m.duration)}};
}

nlohmann::json JsonSummary::ToJson(const L2NormMonitor& m) {
  return {{"name", m.name()},
          {"integral", FiniteJson(m.integral())},
          {"norm", FiniteJson(m.norm())},
          {"bound", FiniteJson(m.bound())},
          {"start_time", FiniteJson(m.start_time())},
          {"last_time", FiniteJson(m.last_time())},
          {"num_samples", m.num_samples()},
          {"exceeded", m.exceeded()},
          {"exceeded_time", FiniteJson(m.exceeded_time())}};
}

nlohmann::json JsonSummary::ToJson(const LyapunovMonitor& m, bool with_samples) {
  nlohmann::json j = {{"name", m.options().name},
                      {"ok", m.ok()},
                      {"violations", m.violations()},
                      {"worst_margin", FiniteJson(m.worst_margin())},
                      {"worst_margin_time", FiniteJson(m.worst_margin_time())},
                      {"first_violation_time", FiniteJson(m.first_violation_time())},
                      {"start_time", FiniteJson(m.start_time())},
                      {"initial_value", FiniteJson(m.initial_value())},
                      {"last_time", FiniteJson(m.last_time())},
                      {"last_value", FiniteJson(m.last_value())},
                      {"supply_integral", FiniteJson(m.supply_integral())},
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
