#include "study/run_output.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <deque>
#include <fstream>
#include <sstream>

#include "analysis/atomic_file.h"
#include "analysis/gnuplot_plot.h"
#include "analysis/json_summary.h"
#include "analysis/write_plots.h"
#include "study/config_loader.h"
#include "study/output_directory.h"
#include "study/stability_json.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

namespace fs = std::filesystem;
using analysis::GnuplotPlot;

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

bool HasColumn(const systems::Logger& log, const std::string& name) {
  const auto& names = log.column_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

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

std::vector<double> ColumnOrEmpty(const diagrams::PaperCaseResult& result,
                                  const std::string& name) {
  if (!result.trajectory || !HasColumn(*result.trajectory, name)) return {};
  return result.trajectory->Column(name);
}

double FirstBelowTime(const diagrams::PaperCaseResult& result, double threshold) {
  const std::vector<double> t = ColumnOrEmpty(result, "t");
  const std::vector<double> f = ColumnOrEmpty(result, "f");
  for (size_t i = 0; i < t.size() && i < f.size(); ++i)
    if (std::abs(f[i]) < threshold) return t[i];
  return std::numeric_limits<double>::infinity();
}

std::string RunLabel(const diagrams::PaperLoopConfig& config) {
  return std::string(diagrams::ToString(config.scenario)) + " / " +
         std::string(diagrams::ToString(config.controller));
}

nlohmann::json MetricsJson(const diagrams::PaperCaseResult& r) {
  const int rows = r.trajectory ? r.trajectory->num_rows() : 0;
  nlohmann::json m;
  m["rows"] = rows;
  if (rows == 0) {
    for (const char* key : {"t_end", "f0", "f_end", "rms_f", "peak_abs_f", "settling_time",
                            "first_below_time", "max_joint_error", "max_abs_estimate", "final_x"})
      m[key] = nullptr;
    m["settles"] = false;
    m["rms_per_period"] = nlohmann::json::array();
    return m;
  }
  const systems::Logger& log = *r.trajectory;
  const std::vector<double> t = log.Column("t");
  m["t_end"] = Finite(t.back());
  m["f0"] = Finite(r.force.initial_value);
  m["f_end"] = Finite(r.force.final_value);
  m["rms_f"] = Finite(r.force.rms);
  m["peak_abs_f"] = Finite(r.force.peak_abs);
  m["threshold"] = r.force.threshold;
  m["settling_time"] = Finite(r.force.time_below);
  m["settles"] = r.force.settles;
  m["first_below_time"] = Finite(FirstBelowTime(r, r.force.threshold));
  nlohmann::json periods = nlohmann::json::array();
  for (double v : r.force.rms_per_period) periods.push_back(Finite(v));
  m["rms_per_period"] = periods;
  m["rms_window"] = r.config.scenario == diagrams::Scenario::kPeriodic
                        ? r.config.EffectiveLearningPeriod()
                        : r.config.EffectiveDuration();
  m["max_joint_error"] = Finite(r.max_joint_error);
  m["max_abs_estimate"] = Finite(r.max_abs_estimate);
  m["final_x"] = Finite(r.final_x);
  nlohmann::json final_values;
  for (const char* name :
       {"xh_hat", "ch_hat", "k1_hat", "k2_hat", "upsilon1", "upsilon2", "upsilon3", "x0", "xd"})
    if (HasColumn(log, name)) final_values[name] = Finite(log.at(rows - 1, log.ColumnIndex(name)));
  m["final_values"] = final_values;
  m["force_metrics"] = analysis::JsonSummary::ToJson(r.force);
  return m;
}

nlohmann::json ParametersJson(const diagrams::PaperLoopConfig& config) {
  nlohmann::json p = nlohmann::json::object();
  for (const auto& info : config.Keys()) {
    char* end = nullptr;
    const double v = std::strtod(info.value.c_str(), &end);
    const bool number = !info.value.empty() && end == info.value.c_str() + info.value.size();
    if (number && std::isfinite(v))
      p[info.key] = v;
    else
      p[info.key] = info.value;
  }
  return p;
}

nlohmann::json StatisticsJson(const diagrams::PaperCaseResult& r, double total_wall_time) {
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
          {"simulated_time", Finite(simulated)},
          {"wall_time", Finite(s.wall_time)},
          {"real_time_factor", s.wall_time > 0 ? Finite(simulated / s.wall_time) : nullptr},
          {"total_wall_time", Finite(total_wall_time)}};
}

nlohmann::json StatusJson(const systems::SimulationStatus& status) {
  return {{"outcome", OutcomeName(status.outcome)},
          {"ok", status.ok()},
          {"time", Finite(status.time)},
          {"message", status.message},
          {"block", status.block},
          {"port", status.port}};
}

nlohmann::json RunSummaryJson(const diagrams::PaperCaseResult& r, double total_wall_time,
                              const std::vector<std::string>& command_line) {
  nlohmann::json j;
  j["tool"] = "forcesync";
  j["command_line"] = command_line;
  j["scenario"] = diagrams::ToString(r.config.scenario);
  j["controller"] = diagrams::ToString(r.config.controller);
  j["duration"] = r.config.EffectiveDuration();
  j["status"] = StatusJson(r.status);
  j["metrics"] = MetricsJson(r);
  j["parameters"] = ParametersJson(r.config);
  j["changed_parameters"] = ChangedKeys(r.config);
  j["statistics"] = StatisticsJson(r, total_wall_time);
  if (r.theorem1.checked) {
    const diagrams::Theorem1Check& t = r.theorem1;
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
  return j;
}

void WriteTrajectoryCsv(const diagrams::PaperCaseResult& result, const fs::path& path) {
  if (!result.trajectory) throw std::runtime_error("trajectory: nothing was logged");
  WriteLoggerCsv(*result.trajectory, path);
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

std::string_view ArmBackendName(plants::ArmBackend backend) {
  return backend == plants::ArmBackend::kSimbody ? "simbody" : "analytic";
}

std::vector<std::string> WriteRunPlots(const diagrams::PaperCaseResult& r, const fs::path& dir) {
  std::vector<std::string> written;
  if (!r.trajectory || r.trajectory->num_rows() < 2) return written;
  const std::string title = RunLabel(r.config);
  const std::vector<double> t = ColumnOrEmpty(r, "t");
  // All figures at once (with gnuplot: one process, its start-up costs more than a figure).
  std::deque<GnuplotPlot> plots;
  std::vector<GnuplotPlot::Figure> figures;
  auto write = [&](GnuplotPlot& plot, const std::string& name) {
    plots.push_back(std::move(plot));
    figures.push_back({&plots.back(), dir / name});
    written.push_back(name);
  };

  GnuplotPlot position(title + ": position and intention");
  position.panel()
      .SetXLabel("t [s]")
      .SetYLabel("x [m]")
      .SetKey("bottom right")
      .AddSeries("x (tip)", t, ColumnOrEmpty(r, "x"))
      .AddSeries("x_h (intention)", t, ColumnOrEmpty(r, "xh"), GnuplotPlot::Style::kDashed)
      .AddSeries("x0 (rest position)", t, ColumnOrEmpty(r, "x0"))
      .AddSeries("x_d (command)", t, ColumnOrEmpty(r, "xd"));
  write(position, "position.png");

  GnuplotPlot force(title + ": interaction force");
  force.panel().SetXLabel("t [s]").SetYLabel("f [N]").AddSeries("f", t, ColumnOrEmpty(r, "f"));
  std::vector<double> abs_f = ColumnOrEmpty(r, "f");
  for (double& v : abs_f) v = v == 0.0 ? std::nan("") : std::abs(v);
  force.AddPanel()
      .SetXLabel("t [s]")
      .SetYLabel("|f| [N]")
      .SetLogY()
      .AddSeries("|f|", t, abs_f)
      .AddHorizontalLine(r.force.threshold, "0.1 N");
  write(force, "force.png");

  if (HasColumn(*r.trajectory, "xh_hat")) {
    GnuplotPlot estimates(title + ": intention estimates");
    estimates.panel()
        .SetXLabel("t [s]")
        .SetYLabel("x̂_h [m]")
        .SetKey("bottom right")
        .AddSeries("x̂_h", t, ColumnOrEmpty(r, "xh_hat"))
        .AddSeries("x_h", t, ColumnOrEmpty(r, "xh"), GnuplotPlot::Style::kDashed);
    estimates.AddPanel()
        .SetXLabel("t [s]")
        .SetYLabel("estimate")
        .AddSeries("ĉ_h", t, ColumnOrEmpty(r, "ch_hat"))
        .AddSeries("k̂1", t, ColumnOrEmpty(r, "k1_hat"))
        .AddSeries("k̂2", t, ColumnOrEmpty(r, "k2_hat"));
    write(estimates, "estimates.png");
  }

  GnuplotPlot joint(title + ": joint tracking error");
  joint.panel()
      .SetXLabel("t [s]")
      .SetYLabel("e [rad]")
      .AddSeries("e1", t, ColumnOrEmpty(r, "e1"))
      .AddSeries("e2", t, ColumnOrEmpty(r, "e2"));
  write(joint, "joint_error.png");

  GnuplotPlot inner(title + ": inner-loop parameter estimates Υ̂");
  auto& panel = inner.panel().SetXLabel("t [s]").SetYLabel("Υ̂");
  for (int i = 1; HasColumn(*r.trajectory, "upsilon" + std::to_string(i)); ++i)
    panel.AddSeries("Υ̂" + std::to_string(i), t, ColumnOrEmpty(r, "upsilon" + std::to_string(i)));
  if (!panel.series().empty()) write(inner, "inner_parameters.png");
  for (auto& [plot, name] : StabilityPlots(r.stability, title)) write(plot, name);  // V(t)
  analysis::WritePlots(figures, r.config.plots_renderer);
  return written;
}

}  // namespace forcesync::study
