#include "study/run_output.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "analysis/atomic_file.h"
#include "analysis/json_summary.h"
#include "control/intention_law.h"
#include "study/output_directory.h"
#include "study/rig_definition.h"
#include "study/stability_json.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::string Printf(const char* format, ...) {
  va_list args;
  va_start(args, format);
  char buffer[512];
  const int n = std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  if (n < 0) return {};
  return std::string(buffer, std::min<size_t>(static_cast<size_t>(n), sizeof buffer - 1));
}

void PrepareOutputDirectory(const fs::path& dir) { OutputDirectory::Prepare(dir); }

std::string_view OutcomeName(systems::SimulationStatus::Outcome outcome) {
  using O = systems::SimulationStatus::Outcome;
  switch (outcome) {
    case O::kReachedEnd:
      return "reached_end";
    case O::kStoppedByMonitor:
      return "stopped_by_monitor";
    case O::kNonFinite:
      return "non_finite";
    case O::kIntegratorFailure:
      return "integrator_failure";
    case O::kBlockError:
      return "block_error";
    case O::kInterrupted:
      return "interrupted";
    case O::kOutOfMemory:
      return "out_of_memory";
  }
  return "unknown";
}

double FirstBelowTime(const RigDefinition& rig, const RunResult& result, double threshold) {
  const std::vector<double> t = result.Column("t");
  const std::vector<double> f = result.Column(rig.roles().force);
  for (size_t i = 0; i < t.size() && i < f.size(); ++i)
    if (std::abs(f[i]) < threshold) return t[i];
  return std::numeric_limits<double>::infinity();
}

nlohmann::json MetricsJson(const RigDefinition& rig, const RunResult& r) {
  const int rows = r.trajectory ? r.trajectory->num_rows() : 0;
  const diagrams::InteractionUnits units =
      r.config ? r.config->units() : diagrams::InteractionUnits::Cartesian();
  nlohmann::json m;
  m["rows"] = rows;
  m["units"] = {{"force", units.force}, {"position", units.position}};
  if (rows == 0) {
    for (const char* key : {"t_end", "f0", "f_end", "rms_f", "peak_abs_f", "settling_time",
                            "first_below_time", "max_abs_estimate", "final_position"})
      m[key] = nullptr;
    m["settles"] = false;
    m["rms_per_period"] = nlohmann::json::array();
    m["peak_per_period"] = nlohmann::json::array();
    for (const MetricDefinition& metric : rig.Metrics()) m[metric.key] = nullptr;
    return m;
  }
  const systems::Logger& log = *r.trajectory;
  m["t_end"] = FiniteJson(log.at(rows - 1, 0));
  m["f0"] = FiniteJson(r.force.initial_value);
  m["f_end"] = FiniteJson(r.force.final_value);
  m["rms_f"] = FiniteJson(r.force.rms);
  m["peak_abs_f"] = FiniteJson(r.force.peak_abs);
  m["threshold"] = r.force.threshold;
  m["settling_time"] = FiniteJson(r.force.time_below);
  m["settles"] = r.force.settles;
  m["first_below_time"] = FiniteJson(FirstBelowTime(rig, r, r.force.threshold));
  nlohmann::json periods = nlohmann::json::array(), peaks = nlohmann::json::array();
  for (double v : r.force.rms_per_period) periods.push_back(FiniteJson(v));
  for (double v : r.peak_per_period) peaks.push_back(FiniteJson(v));
  m["rms_per_period"] = periods;
  m["peak_per_period"] = peaks;
  const diagrams::RigConfig& c = *r.config;
  m["rms_window"] = c.loop.scenario == diagrams::Scenario::kPeriodic
                        ? control::EffectiveLearningPeriod(c.LawContextOf())
                        : c.EffectiveDuration();
  m["max_abs_estimate"] = FiniteJson(r.max_abs_estimate);
  m["final_position"] = FiniteJson(r.final_position);
  for (const RunMetric& metric : r.metrics) m[metric.key] = FiniteJson(metric.value);
  nlohmann::json final_values = nlohmann::json::object();
  std::vector<std::string> names = rig.EstimateColumns();
  names.insert(names.end(), {"x0", rig.roles().command});
  for (const std::string& name : names)
    if (r.HasColumn(name)) final_values[name] = FiniteJson(log.at(rows - 1, log.ColumnIndex(name)));
  m["final_values"] = final_values;
  m["force_metrics"] = analysis::JsonSummary::ToJson(r.force);
  return m;
}

nlohmann::json KeyValuesJson(const std::vector<config::KeyInfo>& keys) {
  nlohmann::json p = nlohmann::json::object();
  for (const config::KeyInfo& info : keys) {
    if (std::isfinite(info.number))
      p[info.key] = info.number;
    else
      p[info.key] = info.value;
  }
  return p;
}

nlohmann::json ParametersJson(const diagrams::RigConfig& config) {
  return KeyValuesJson(config.KeyInfos());
}

nlohmann::json StatisticsJson(const RunResult& r, double total_wall_time) {
  const systems::SimulatorStats& s = r.stats;
  const double simulated = r.trajectory && r.trajectory->num_rows() > 0
                               ? r.trajectory->at(r.trajectory->num_rows() - 1, 0)
                               : r.status.time;
  return {{"steps", s.steps},
          {"rhs_evaluations", s.rhs_evaluations},
          {"events", s.events},
          {"discrete_updates", s.discrete_updates},
          {"integrator_restarts", s.integrator_restarts},
          {"logged_rows", s.logged_rows},
          {"simulated_time", FiniteJson(simulated)},
          {"wall_time", FiniteJson(s.wall_time)},
          {"real_time_factor", s.wall_time > 0 ? FiniteJson(simulated / s.wall_time) : nullptr},
          {"total_wall_time", FiniteJson(total_wall_time)}};
}

nlohmann::json StatusJson(const systems::SimulationStatus& status) {
  return {{"outcome", OutcomeName(status.outcome)},
          {"ok", status.ok()},
          {"time", FiniteJson(status.time)},
          {"message", status.message},
          {"block", status.block},
          {"port", status.port}};
}

nlohmann::json RunSummaryJson(const RigDefinition& rig, const RunResult& r, double total_wall_time,
                              const std::vector<std::string>& command_line) {
  nlohmann::json j;
  j["tool"] = "forcesync";
  j["rig"] = std::string(rig.name());
  j["command_line"] = command_line;
  j["scenario"] = diagrams::ToString(r.config->loop.scenario);
  j["controller"] = r.config->loop.law;
  j["duration"] = r.config->EffectiveDuration();
  j["status"] = StatusJson(r.status);
  j["metrics"] = MetricsJson(rig, r);
  j["parameters"] = ParametersJson(*r.config);
  j["changed_parameters"] = r.config->ChangedKeys();
  j["statistics"] = StatisticsJson(r, total_wall_time);
  if (r.theorem1.checked) {
    const Theorem1Check& t = r.theorem1;
    j["stability"]["theorem1"] = {{"statement",
                                   "V1 = |theta_hat - theta|^2 / (2 gamma), dV1/dt <= -f^2/k_h, "
                                   "so int f^2 dt <= k_h V1(0)"},
                                  {"V1_initial", t.v_initial},
                                  {"V1_final", t.v_final},
                                  {"int_f_squared", t.force_l2_squared},
                                  {"l2_bound_k_h_V1_0", t.l2_bound},
                                  {"l2_bound_holds", t.l2_bound_holds},
                                  {"pointwise_violations", t.violations},
                                  {"worst_pointwise_margin", t.worst_margin}};
  }
  AddStabilityJson(r.stability, &j);  // stability.lyapunov: every statement of §5
  j["parameter_changes"] = ParameterChangesJson(r.live.changes);
  if (r.live.counters) j["live"] = LiveCountersJson(r.live.address, *r.live.counters);
  return j;
}

void WriteLoggerCsv(const systems::Logger& log, const fs::path& path) {
  // Streamed to a unique temporary beside `path` and renamed (analysis::AtomicFile): the CSV of
  // a long run is tens of MB, and building it in memory first costs more than the simulation.
  const fs::path temporary = analysis::AtomicFile::CreateTemporaryBeside(path, "trajectory");
  bool ok = false;
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (out) {
      log.WriteCsv(out);
      out.flush();
      ok = static_cast<bool>(out);
    }
  }
  if (!ok) {
    std::error_code ec;
    fs::remove(temporary, ec);
    throw std::runtime_error("trajectory: cannot write '" + path.string() +
                             "': write failed (disk full?)");
  }
  analysis::AtomicFile::Commit(temporary, path, "trajectory");
}

}  // namespace forcesync::study
