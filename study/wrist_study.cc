#include "study/wrist_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <mutex>
#include <new>
#include <thread>

#include "analysis/gnuplot_plot.h"
#include "analysis/json_summary.h"
#include "analysis/markdown_report.h"
#include "analysis/write_plots.h"
#include "diagrams/wrist_loop.h"
#include "study/run_in_parallel.h"
#include "study/run_output.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

namespace fs = std::filesystem;
using analysis::GnuplotPlot;
using analysis::MarkdownReport;
using diagrams::Controller;
using diagrams::Scenario;
using diagrams::WristCaseResult;
using diagrams::WristLoopConfig;

constexpr double kDegree = 3.14159265358979323846 / 180.0;

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string Number(double v, const char* format = "%.4g") {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return Printf(format, v);
}

std::string List(const std::vector<double>& v, const char* format = "%.4f") {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + Number(x, format);
  return s.empty() ? "—" : s;
}

std::vector<double> Column(const WristCaseResult& r, const std::string& name) {
  if (!r.trajectory) return {};
  const auto& names = r.trajectory->column_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) return {};
  return r.trajectory->Column(name);
}

/// |τ| at the logged row nearest t.
double TorqueAt(const WristCaseResult& r, double t) {
  const systems::Logger& log = *r.trajectory;
  const int row = static_cast<int>(std::lround(t / r.config.log_period));
  return std::abs(log.at(std::min(row, log.num_rows() - 1), log.ColumnIndex("tau")));
}

/// The first time θ comes within `tol` of `target` [s], or +inf.
double TimeWithin(const WristCaseResult& r, double target, double tol) {
  const systems::Logger& log = *r.trajectory;
  const int theta = log.ColumnIndex("theta");
  for (int row = 0; row < log.num_rows(); ++row)
    if (std::abs(log.at(row, theta) - target) < tol) return log.at(row, 0);
  return std::numeric_limits<double>::infinity();
}

nlohmann::json KeysJson(const std::vector<WristLoopConfig::KeyInfo>& keys) {
  nlohmann::json p = nlohmann::json::object();
  for (const auto& info : keys) {
    char* end = nullptr;
    const double v = std::strtod(info.value.c_str(), &end);
    const bool number = !info.value.empty() && end == info.value.c_str() + info.value.size();
    p[info.key] = number && std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(info.value);
  }
  return p;
}

}  // namespace

const WristStudyRun* WristStudy::Find(const std::string& name) const {
  for (const WristStudyRun& r : runs)
    if (r.name == name) return &r;
  return nullptr;
}

std::string WristRunLabel(const WristLoopConfig& config) {
  return std::string(diagrams::ToString(config.scenario)) + " / " +
         std::string(diagrams::ToString(config.controller));
}

WristStudy PlanWristStudy(const ResolvedWristConfig& base, const StudyOptions& options) {
  struct Case {
    Scenario scenario;
    Controller controller;
    double gamma;  // 0: the config's
    const char* suffix;
    const char* reading;
  };
  const WristLoopConfig& b = base.config;
  const Case cases[] = {
      {Scenario::kPointToPoint, Controller::kImpedance, 0, "", "paper"},
      {Scenario::kPointToPoint, Controller::kAdaptive, 0, "", "paper"},
      {Scenario::kPointToPoint, Controller::kAdaptive, 2.0 / b.c_d, "-gamma-Cd-2",
       "γ = 2/C_d (γ C_d = 2 > 1): where this model lets the adaptive law beat damping control"},
      {Scenario::kPeriodic, Controller::kImpedance, 0, "", "paper"},
      {Scenario::kPeriodic, Controller::kLearning, 0, "", "paper"},
      {Scenario::kArbitrary, Controller::kImpedance, 0, "", "paper"},
      {Scenario::kArbitrary, Controller::kNn, 0, "", "paper"},
      {Scenario::kArbitrary, Controller::kNn, 0.25, "-gamma-0.25",
       "γ = 0.25 (γ_eff C_d ≈ 1.8 > 1): the network needs less torque than damping control"},
      {Scenario::kArbitrary, Controller::kNn, b.nn_gamma / b.controller_period, "-per-tick",
       "γ/dt: the paper's γ = 0.01 applied once per controller tick"},
  };
  auto name_of = [](const Case& c) {
    return std::string(diagrams::ToString(c.scenario)) + "-" +
           std::string(diagrams::ToString(c.controller)) + c.suffix;
  };
  std::vector<bool> selected(std::size(cases), options.cases.empty());
  for (const std::string& wanted : options.cases) {
    bool known = false;
    for (size_t i = 0; i < std::size(cases); ++i)
      if (wanted == diagrams::ToString(cases[i].scenario) || wanted == name_of(cases[i])) {
        selected[i] = true;
        known = true;
      }
    if (!known) {
      std::string allowed = "point-to-point, periodic, arbitrary";
      for (const Case& c : cases) allowed += ", " + name_of(c);
      throw UsageError("--cases: '" + wanted + "' is unknown; allowed: " + allowed);
    }
  }
  WristStudy study;
  study.warnings = base.warnings;
  for (size_t i = 0; i < std::size(cases); ++i) {
    const Case& c = cases[i];
    if (!selected[i]) {
      study.omitted.push_back(name_of(c));
      continue;
    }
    WristStudyRun run;
    run.config = b;
    run.config.scenario = c.scenario;
    run.config.controller = c.controller;
    if (c.gamma > 0) {
      if (c.controller == Controller::kAdaptive) run.config.adaptive_gamma = c.gamma;
      if (c.controller == Controller::kNn) run.config.nn_gamma = c.gamma;
    }
    run.name = name_of(c);
    run.reading = c.reading;
    try {
      ValidateConfig(run.config, base.origin);
      run.budget = RunBudget::Of(run.config);
      run.budget.Check(options.limits, base.origin);
    } catch (const UsageError& e) {
      throw UsageError(run.name + ": " + e.what());
    }
    run.config.settings.max_steps =
        std::min(run.config.settings.max_steps, run.budget.max_steps_between_events);
    run.instabilities = KnownInstabilitiesOf(run.config);
    for (const KnownInstability& k : run.instabilities)
      study.warnings.push_back(run.name + ": " + k.message + " (" + k.reference + ")");
    try {
      diagrams::BuildWristLoop(run.config);
    } catch (const std::exception& e) {
      throw UsageError(run.name + ": " + e.what());
    }
    study.runs.push_back(std::move(run));
  }
  for (const auto& [key, where] : base.origin) {
    bool read = false;
    for (const WristStudyRun& run : study.runs) read = read || run.config.KeyInEffect(key);
    if (read) continue;
    std::string used_by = "?";
    for (const auto& info : b.Keys())
      if (info.key == key) used_by = info.used_by;
    const std::string warning = where + ": key '" + key +
                                "' is not used by any run of the study (read by: " + used_by + ")";
    if (options.strict) throw UsageError(warning + " (--strict makes an unused key an error)");
    study.warnings.push_back(warning);
  }
  return study;
}

namespace {

void RunOneWrist(WristStudyRun& run, const diagrams::ProgressCallback& progress,
                 const std::atomic<bool>* stop) {
  const auto start = std::chrono::steady_clock::now();
  if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
    run.error = "not run: interrupted";
    return;
  }
  try {
    run.result = diagrams::RunWristCase(run.config, progress, diagrams::BuildWristWorld, stop);
    run.ran = true;
  } catch (const std::bad_alloc&) {
    run.error = "out of memory while building or running the loop";
  } catch (const std::exception& e) {
    run.error = e.what();
  }
  run.total_wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

bool RunWristStudy(WristStudy* study, const WristStudyCallbacks& callbacks, int jobs,
                   const std::atomic<bool>* stop) {
  const int n = static_cast<int>(study->runs.size());
  std::mutex lock;  // the callbacks, one at a time
  auto run_index = [&](int i, bool with_progress) {
    WristStudyRun& run = study->runs[i];
    diagrams::ProgressCallback progress;
    {
      std::lock_guard<std::mutex> guard(lock);
      if (callbacks.started) callbacks.started(i, n, run);
      if (with_progress && callbacks.progress) progress = callbacks.progress(i, n, run);
    }
    RunOneWrist(run, progress, stop);
    std::lock_guard<std::mutex> guard(lock);
    if (callbacks.finished) callbacks.finished(i, n, run);
  };
  RunInParallel(n, jobs, run_index);
  bool all_ok = true;
  for (const WristStudyRun& run : study->runs) all_ok = all_ok && run.ok();
  return all_ok;
}

std::vector<BoundCheck> EvaluateWristBounds(const WristStudy& study) {
  std::vector<BoundCheck> checks;
  // A run --cases left out stands in as a placeholder: its bounds are skipped, not failed.
  std::deque<WristStudyRun> placeholders;
  auto find = [&](const std::string& name) -> const WristStudyRun* {
    if (const WristStudyRun* r = study.Find(name)) return r;
    if (std::find(study.omitted.begin(), study.omitted.end(), name) == study.omitted.end())
      return nullptr;
    WristStudyRun& placeholder = placeholders.emplace_back();
    placeholder.name = name;
    placeholder.error = kNotInCases;
    return &placeholder;
  };
  auto add = [&](std::string name, std::string bound, std::vector<const WristStudyRun*> runs,
                 const std::function<void(BoundCheck&)>& judge) {
    checks.push_back(JudgeOverRuns(std::move(name), std::move(bound), runs, judge));
  };
  const WristStudyRun* p_imp = find("point-to-point-impedance");
  const WristStudyRun* p_ada = find("point-to-point-adaptive");
  const WristStudyRun* p_ada2 = find("point-to-point-adaptive-gamma-Cd-2");
  const WristStudyRun* q_imp = find("periodic-impedance");
  const WristStudyRun* q_lrn = find("periodic-learning");
  const WristStudyRun* a_imp = find("arbitrary-impedance");
  const WristStudyRun* a_nn = find("arbitrary-nn");
  const WristStudyRun* a_nn2 = find("arbitrary-nn-gamma-0.25");
  const WristStudyRun* a_tick = find("arbitrary-nn-per-tick");

  // The drive: its position loop's stiffness η N k_t K_p ≈ 158 N m/rad against |τ| < 1 N m.
  std::vector<const WristStudyRun*> all;
  for (const WristStudyRun& r : study.runs) all.push_back(&r);
  if (all.empty()) all.push_back(nullptr);
  add("every run: the drive tracks θ_r", "max |θ_r − θ| < 1e-3 rad", all, [&](BoundCheck& c) {
    double worst = 0;
    for (const WristStudyRun* r : all) worst = std::max(worst, r->result.max_tracking_error);
    c.measured = Number(worst, "%.2g") + " rad";
    c.pass = worst < 1e-3;
  });
  add("every run: the motor current stays far from its limit", "max |i| < i_max / 5", all,
      [&](BoundCheck& c) {
        double worst = 0, limit = 1e300;
        for (const WristStudyRun* r : all) {
          worst = std::max(worst, r->result.max_abs_current);
          limit = std::min(limit, r->config.motion_regulator.current_limit / 5);
        }
        c.measured = Number(worst, "%.3f") + " A (limit/5 = " + Number(limit, "%.2f") + " A)";
        c.pass = worst < limit;
      });
  add("point to point, impedance: τ → 0",
      "|τ| < 0.01 N m for good before the move's end + 5 T_imp; |τ(end)| < 1e-6 N m", {p_imp},
      [&](BoundCheck& c) {
        const WristLoopConfig& k = p_imp->config;
        const double T_imp = (k.c_d + k.c_h) / k.k_h;
        const auto& m = p_imp->result.torque;
        c.measured = (m.settles ? Number(m.time_below, "%.2f") + " s" : std::string("never")) +
                     "; " + Number(m.final_abs, "%.2g") + " N m";
        c.pass = m.settles && m.time_below < k.move_start + k.move_duration + 5 * T_imp &&
                 m.final_abs < 1e-6;
      });
  add("point to point, adaptive (paper's γ): τ → 0 at the predicted rate",
      "decay rate of |τ| over [4 s, end] within 25 % of k_h/(1/γ + c_h)", {p_ada},
      [&](BoundCheck& c) {
        const WristLoopConfig& k = p_ada->config;
        const double rate = k.k_h / (1.0 / k.adaptive_gamma + k.c_h);
        const double end = k.EffectiveDuration();
        const double measured =
            std::log(TorqueAt(p_ada->result, 4.0) / TorqueAt(p_ada->result, end)) / (end - 4.0);
        c.measured = Number(measured, "%.3f") + " /s (predicted " + Number(rate, "%.3f") + " /s)";
        c.pass = std::abs(measured - rate) <= 0.25 * rate;
      });
  add("point to point, adaptive (paper's γ): slower than impedance, since γ C_d < 1",
      "γ C_d < 1 and RMS τ > 3× impedance's", {p_ada, p_imp}, [&](BoundCheck& c) {
        const double gcd = p_ada->config.adaptive_gamma * p_ada->config.c_d;
        const double ratio = p_ada->result.torque.rms / p_imp->result.torque.rms;
        c.measured = "γ C_d = " + Number(gcd, "%.3f") + "; RMS ratio " + Number(ratio, "%.2f");
        c.pass = gcd < 1 && ratio > 3;
      });
  add("point to point, adaptive at γ C_d = 2: faster than impedance",
      "peak and RMS τ < 0.75× impedance's; within 1° of the target ≥ 0.2 s earlier",
      {p_ada2, p_imp}, [&](BoundCheck& c) {
        const auto& a = p_ada2->result.torque;
        const auto& i = p_imp->result.torque;
        const double target = p_ada2->config.target_angle;
        const double ta = TimeWithin(p_ada2->result, target, kDegree);
        const double ti = TimeWithin(p_imp->result, target, kDegree);
        c.measured = "peak " + Number(a.peak_abs, "%.3f") + " vs " + Number(i.peak_abs, "%.3f") +
                     " N m, RMS " + Number(a.rms, "%.4f") + " vs " + Number(i.rms, "%.4f") +
                     " N m, within 1° at " + Number(ta, "%.2f") + " vs " + Number(ti, "%.2f") +
                     " s";
        c.pass = a.peak_abs < 0.75 * i.peak_abs && a.rms < 0.75 * i.rms && ta < ti - 0.2;
      });
  add("periodic, learning: the first iteration is impedance control",
      "period-1 RMS within 1 % of impedance's", {q_lrn, q_imp}, [&](BoundCheck& c) {
        const auto& l = q_lrn->result.torque.rms_per_period;
        const auto& i = q_imp->result.torque.rms_per_period;
        if (l.empty() || i.empty()) {
          c.measured = "no whole period";
          return;
        }
        c.measured = Number(l[0], "%.4f") + " vs " + Number(i[0], "%.4f") + " N m";
        c.pass = std::abs(l[0] - i[0]) <= 0.01 * i[0];
      });
  add("periodic, learning: first-iteration peak comparable with the paper's ≈ 0.4 N m",
      "period-1 peak in (0.25, 0.5) N m", {q_lrn}, [&](BoundCheck& c) {
        const auto& p = q_lrn->result.peak_torque_per_period;
        c.measured = p.empty() ? "no whole period" : Number(p[0], "%.3f") + " N m";
        c.pass = !p.empty() && p[0] > 0.25 && p[0] < 0.5;
      });
  add("periodic, learning: the torque falls iteration by iteration",
      "RMS τ per period strictly decreasing", {q_lrn}, [&](BoundCheck& c) {
        const auto& rms = q_lrn->result.torque.rms_per_period;
        c.measured = List(rms) + " N m";
        c.pass = rms.size() >= 2;
        for (size_t j = 1; j < rms.size(); ++j) c.pass = c.pass && rms[j] < rms[j - 1];
      });
  add("periodic, learning: below 0.1 N m by the 6th iteration, and below the contraction",
      "period-6 peak < 0.1 N m and < peak₁ (1 + γ k_h)⁻⁵", {q_lrn}, [&](BoundCheck& c) {
        const auto& p = q_lrn->result.peak_torque_per_period;
        const WristLoopConfig& k = q_lrn->config;
        if (p.size() < 6) {
          c.measured = "only " + std::to_string(p.size()) + " whole periods";
          return;
        }
        const double contraction = p[0] * std::pow(1.0 + k.learning_gamma * k.k_h, -5.0);
        c.measured =
            "peaks " + List(p, "%.4f") + " N m (contraction " + Number(contraction, "%.4f") + ")";
        c.pass = p[5] < 0.1 && p[5] < contraction;
      });
  add("periodic, impedance repeats itself", "RMS per period equal within 0.1 %", {q_imp},
      [&](BoundCheck& c) {
        const auto& rms = q_imp->result.torque.rms_per_period;
        c.measured = List(rms) + " N m";
        c.pass = !rms.empty();
        for (double v : rms) c.pass = c.pass && std::abs(v - rms[0]) <= 1e-3 * rms[0];
      });
  add("arbitrary, network (paper's γ): more torque than impedance, since γ_eff C_d < 1",
      "γ (1 + p) C_d < 1 and RMS τ > 2× impedance's", {a_nn, a_imp}, [&](BoundCheck& c) {
        const WristLoopConfig& k = a_nn->config;
        const double geff = k.nn_gamma * (1 + k.nn_bases) * k.c_d;
        const double ratio = a_nn->result.torque.rms / a_imp->result.torque.rms;
        c.measured =
            "γ (1 + p) C_d = " + Number(geff, "%.3f") + "; RMS ratio " + Number(ratio, "%.2f");
        c.pass = geff < 1 && ratio > 2;
      });
  add("arbitrary, network at γ_eff C_d > 1: less torque than impedance",
      "RMS τ < 0.85× and peak < impedance's", {a_nn2, a_imp}, [&](BoundCheck& c) {
        const auto& n = a_nn2->result.torque;
        const auto& i = a_imp->result.torque;
        c.measured = "RMS " + Number(n.rms, "%.4f") + " vs " + Number(i.rms, "%.4f") +
                     " N m, peak " + Number(n.peak_abs, "%.3f") + " vs " +
                     Number(i.peak_abs, "%.3f") + " N m";
        c.pass = n.rms < 0.85 * i.rms && n.peak_abs < i.peak_abs;
      });
  add("arbitrary, network with γ per tick: far less torque than impedance",
      "RMS τ < 0.1× and peak < 0.2× impedance's", {a_tick, a_imp}, [&](BoundCheck& c) {
        const auto& n = a_tick->result.torque;
        const auto& i = a_imp->result.torque;
        c.measured = "RMS " + Number(n.rms, "%.4f") + " vs " + Number(i.rms, "%.4f") +
                     " N m, peak " + Number(n.peak_abs, "%.3f") + " vs " +
                     Number(i.peak_abs, "%.3f") + " N m";
        c.pass = n.rms < 0.1 * i.rms && n.peak_abs < 0.2 * i.peak_abs;
      });
  return checks;
}

nlohmann::json WristRunSummaryJson(const WristCaseResult& r, double total_wall_time,
                                   const std::vector<std::string>& command_line) {
  nlohmann::json j;
  j["tool"] = "forcesync";
  j["rig"] = "wrist";
  j["command_line"] = command_line;
  j["scenario"] = diagrams::ToString(r.config.scenario);
  j["controller"] = diagrams::ToString(r.config.controller);
  j["duration"] = r.config.EffectiveDuration();
  j["status"] = StatusJson(r.status);
  nlohmann::json m;
  const int rows = r.trajectory ? r.trajectory->num_rows() : 0;
  m["rows"] = rows;
  m["tau0"] = Finite(r.torque.initial_value);
  m["tau_end"] = Finite(r.torque.final_value);
  m["rms_tau"] = Finite(r.torque.rms);
  m["peak_abs_tau"] = Finite(r.torque.peak_abs);
  m["threshold"] = r.torque.threshold;
  m["settling_time"] = Finite(r.torque.time_below);
  m["settles"] = r.torque.settles;
  nlohmann::json rms = nlohmann::json::array(), peaks = nlohmann::json::array();
  for (double v : r.torque.rms_per_period) rms.push_back(Finite(v));
  for (double v : r.peak_torque_per_period) peaks.push_back(Finite(v));
  m["rms_per_period"] = rms;
  m["peak_per_period"] = peaks;
  m["max_tracking_error"] = Finite(r.max_tracking_error);
  m["max_abs_current"] = Finite(r.max_abs_current);
  m["max_abs_estimate"] = Finite(r.max_abs_estimate);
  m["final_angle"] = Finite(r.final_angle);
  m["torque_metrics"] = analysis::JsonSummary::ToJson(r.torque);
  j["metrics"] = m;
  j["parameters"] = KeysJson(r.config.Keys());
  j["changed_parameters"] = ChangedKeys(r.config);
  const systems::SimulatorStats& s = r.stats;
  const double simulated = rows > 0 ? r.trajectory->at(rows - 1, 0) : r.status.time;
  j["statistics"] = {
      {"steps", s.steps},
      {"rhs_evaluations", s.rhs_evaluations},
      {"events", s.events},
      {"discrete_updates", s.discrete_updates},
      {"logged_rows", s.logged_rows},
      {"simulated_time", Finite(simulated)},
      {"wall_time", Finite(s.wall_time)},
      {"real_time_factor", s.wall_time > 0 ? Finite(simulated / s.wall_time) : nlohmann::json()},
      {"total_wall_time", Finite(total_wall_time)}};
  return j;
}

std::vector<std::string> WriteWristRunPlots(const WristCaseResult& r, const fs::path& dir) {
  std::vector<std::string> written;
  if (!r.trajectory || r.trajectory->num_rows() < 2) return written;
  const std::string title = WristRunLabel(r.config);
  const std::vector<double> t = Column(r, "t");
  auto degrees = [&](const std::string& name) {
    std::vector<double> v = Column(r, name);
    for (double& x : v) x /= kDegree;
    return v;
  };
  std::deque<GnuplotPlot> plots;
  std::vector<GnuplotPlot::Figure> figures;
  auto add = [&](GnuplotPlot& plot, const std::string& name) {
    plots.push_back(std::move(plot));
    figures.push_back({&plots.back(), dir / name});
    written.push_back(name);
  };
  GnuplotPlot angle(title + ": joint angle and intention");
  auto& a = angle.panel().SetXLabel("t [s]").SetYLabel("θ [°]").SetKey("bottom right");
  a.AddSeries("θ", t, degrees("theta"));
  if (!Column(r, "theta_h").empty())
    a.AddSeries("θ_h (intention)", t, degrees("theta_h"), GnuplotPlot::Style::kDashed);
  a.AddSeries("x_d (command)", t, degrees("xd"));
  add(angle, "angle.png");

  GnuplotPlot torque(title + ": external torque");
  torque.panel().SetXLabel("t [s]").SetYLabel("τ [N m]").AddSeries("τ", t, Column(r, "tau"));
  std::vector<double> abs_tau = Column(r, "tau");
  for (double& v : abs_tau) v = v == 0.0 ? std::nan("") : std::abs(v);
  torque.AddPanel()
      .SetXLabel("t [s]")
      .SetYLabel("|τ| [N m]")
      .SetLogY()
      .AddSeries("|τ|", t, abs_tau)
      .AddHorizontalLine(r.config.torque_threshold, Number(r.config.torque_threshold) + " N m");
  add(torque, "torque.png");

  if (!Column(r, "xh_hat").empty()) {
    GnuplotPlot estimates(title + ": intention estimates");
    estimates.panel().SetXLabel("t [s]").SetYLabel("θ̂_h [°]").AddSeries("θ̂_h", t,
                                                                        degrees("xh_hat"));
    estimates.AddPanel()
        .SetXLabel("t [s]")
        .SetYLabel("estimate")
        .AddSeries("ĉ_h", t, Column(r, "ch_hat"))
        .AddSeries("k̂1", t, Column(r, "k1_hat"))
        .AddSeries("k̂2", t, Column(r, "k2_hat"));
    add(estimates, "estimates.png");
  }
  if (!Column(r, "current").empty()) {
    GnuplotPlot drive(title + ": the drive");
    drive.panel().SetXLabel("t [s]").SetYLabel("i [A]").AddSeries("motor current", t,
                                                                  Column(r, "current"));
    std::vector<double> err = Column(r, "theta_r");
    const std::vector<double> theta = Column(r, "theta");
    for (size_t i = 0; i < err.size() && i < theta.size(); ++i) err[i] = (err[i] - theta[i]);
    drive.AddPanel().SetXLabel("t [s]").SetYLabel("θ_r − θ [rad]").AddSeries("tracking", t, err);
    add(drive, "drive.png");
  }
  analysis::WritePlots(figures, r.config.plots_renderer);
  return written;
}

StudyOutputs WriteWristStudy(const WristStudy& study, const fs::path& out,
                             const ReportContext& context, bool plots) {
  OutputDirectory dir = OutputDirectory::Prepare(out);
  return WriteWristStudy(study, dir, context, plots);
}

StudyOutputs WriteWristStudy(const WristStudy& study, OutputDirectory& directory,
                             const ReportContext& context, bool plots) {
  const fs::path& out = directory.path();
  for (const WristStudyRun& run : study.runs) {
    if (!run.ran) continue;
    const fs::path dir = out / run.name;
    fs::create_directories(dir);
    nlohmann::json files = nlohmann::json::array();
    if (run.result.trajectory) {
      WriteLoggerCsv(*run.result.trajectory, dir / "trajectory.csv");
      directory.Wrote(run.name + "/trajectory.csv");
      files.push_back("trajectory.csv");
    }
    files.push_back("summary.json");
    nlohmann::json summary =
        WristRunSummaryJson(run.result, run.total_wall_time, context.command_line);
    summary["reading"] = run.reading;
    nlohmann::json instabilities = nlohmann::json::array();
    for (const KnownInstability& k : run.instabilities) instabilities.push_back(k.ToJson());
    summary["known_instabilities"] = instabilities;
    summary["files"] = files;
    analysis::JsonSummary::WriteTo(summary, dir / "summary.json");
    directory.Wrote(run.name + "/summary.json");
  }
  StudyOutputs outputs;
  outputs.checks = EvaluateWristBounds(study);
  for (const BoundCheck& c : outputs.checks) outputs.failed_checks += c.pass || c.skipped ? 0 : 1;

  // Figures in the spirit of the paper's Figs. 14–19: angle and torque, impedance vs each law.
  std::deque<GnuplotPlot> figs;
  std::vector<GnuplotPlot::Figure> batch;
  auto figure = [&](const std::string& file, const std::string& caption,
                    std::vector<const WristStudyRun*> runs, const std::string& scenario) {
    for (const WristStudyRun* r : runs)
      if (!r || !r->ran || !r->result.trajectory || r->result.trajectory->num_rows() < 2) {
        outputs.figures.push_back({file, caption, false});
        return;
      }
    GnuplotPlot plot("Wrist, " + scenario);
    auto& top = plot.panel().SetXLabel("t [s]").SetYLabel("θ [°]").SetKey("bottom right");
    auto& bottom = plot.AddPanel().SetXLabel("t [s]").SetYLabel("τ [N m]");
    for (const WristStudyRun* r : runs) {
      std::vector<double> theta = Column(r->result, "theta");
      for (double& x : theta) x /= kDegree;
      const std::string label = r->name.substr(r->name.find('-', scenario.size()) + 1);
      top.AddSeries(label, Column(r->result, "t"), theta);
      bottom.AddSeries(label, Column(r->result, "t"), Column(r->result, "tau"));
    }
    std::vector<double> theta_h = Column(runs.front()->result, "theta_h");
    for (double& x : theta_h) x /= kDegree;
    if (!theta_h.empty())
      top.AddSeries("intention", Column(runs.front()->result, "t"), theta_h,
                    GnuplotPlot::Style::kDashed);
    bottom.AddHorizontalLine(0.0);
    figs.push_back(std::move(plot));
    batch.push_back({&figs.back(), out / "figures" / file});
    outputs.figures.push_back({file, caption, true});
  };
  figure("wrist_point_to_point.png",
         "Point to point (≈ 25°): impedance, adaptive at the paper's γ and at γ C_d = 2 "
         "(cf. Figs. 14–15)",
         {study.Find("point-to-point-impedance"), study.Find("point-to-point-adaptive"),
          study.Find("point-to-point-adaptive-gamma-Cd-2")},
         "point-to-point");
  figure("wrist_periodic.png",
         "Periodic (every 12.6 s): impedance vs the learning law (cf. Figs. 16–17)",
         {study.Find("periodic-impedance"), study.Find("periodic-learning")}, "periodic");
  figure("wrist_arbitrary.png",
         "Arbitrary: impedance vs the network at the paper's γ, at γ = 0.25 and per tick "
         "(cf. Figs. 18–19)",
         {study.Find("arbitrary-impedance"), study.Find("arbitrary-nn"),
          study.Find("arbitrary-nn-gamma-0.25"), study.Find("arbitrary-nn-per-tick")},
         "arbitrary");
  if (plots && !batch.empty()) {
    try {
      fs::create_directories(out / "figures");
      analysis::WritePlots(batch, study.runs.empty() ? analysis::PlotRenderer::kBuiltin
                                                     : study.runs.front().config.plots_renderer);
    } catch (const std::exception& e) {
      outputs.plot_error = e.what();
    }
  }
  if (!plots || !outputs.plot_error.empty())
    for (StudyFigure& f : outputs.figures) f.written = false;
  for (const StudyFigure& f : outputs.figures)
    if (f.written) directory.Wrote("figures/" + f.file);

  MarkdownReport report;
  report.AddHeading(1, "forcesync: the wrist experiment (Li & Ge, Section 5.2) in simulation");
  report.AddParagraph(
      "One wrist joint in joint space (angle θ, external torque τ), driven by a simulated Maxon "
      "EPOS2 in position mode, with the paper's experiment values (M_d = 0.01, C_d = 0.8, "
      "G_d = 0; γ = 0.06, 0.36, 0.01; NN p = 10, η = 1, μ = 0). docs/wrist_experiment.md derives "
      "every bound below. At the paper's gains γ C_d < 1, so the adaptive and network laws "
      "integrate the torque more weakly than damping control does and need more torque; the runs "
      "marked with another reading show the paper's claims where this model lets them hold.");
  std::vector<std::vector<MarkdownReport::Cell>> rows;
  for (const WristStudyRun& r : study.runs) {
    const auto& m = r.result.torque;
    rows.push_back({r.name, r.reading, r.ok() ? "completed" : (r.ran ? "stopped" : "failed"),
                    r.ok() ? MarkdownReport::Cell(m.rms) : MarkdownReport::Cell("—"),
                    r.ok() ? MarkdownReport::Cell(m.peak_abs) : MarkdownReport::Cell("—"),
                    r.ok() ? MarkdownReport::Cell(m.final_abs) : MarkdownReport::Cell("—")});
  }
  if (!study.omitted.empty()) {
    std::string omitted;
    for (const std::string& name : study.omitted) omitted += (omitted.empty() ? "" : ", ") + name;
    report.AddParagraph("Runs left out by --cases (their bounds are skipped): " + omitted + ".");
  }
  if (!study.warnings.empty()) {
    report.AddHeading(2, "Warnings");
    report.AddBulletList(study.warnings);
  }
  if (!outputs.plot_error.empty())
    report.AddParagraph("**The figures could not be drawn:** " + outputs.plot_error +
                        " (`--no-plots` runs without gnuplot).");
  report.AddHeading(2, "Runs");
  report.AddTable({"run", "gains", "status", "RMS τ [N m]", "peak τ [N m]", "|τ| at the end [N m]"},
                  rows);
  report.AddHeading(2, "Acceptance bounds");
  std::vector<std::vector<MarkdownReport::Cell>> check_rows;
  for (const BoundCheck& c : outputs.checks)
    check_rows.push_back(
        {c.name, c.bound, c.measured, c.skipped ? "skipped" : (c.pass ? "pass" : "FAIL")});
  report.AddTable({"check", "bound", "measured", "result"}, check_rows);
  report.AddHeading(2, "Figures");
  for (const StudyFigure& f : outputs.figures) {
    if (f.written)
      report.AddImage(f.caption, "figures/" + f.file);
    else
      report.AddParagraph(f.caption + ": not drawn" +
                          (!plots                        ? std::string()
                           : !outputs.plot_error.empty() ? " (gnuplot failed)"
                                                         : " (a run is missing)"));
  }
  std::string command;
  for (const std::string& w : context.command_line) command += (command.empty() ? "" : " ") + w;
  report.AddHeading(2, "How this was made");
  report.AddCodeBlock(command.empty() ? "(library call)" : command);
  if (!context.changed_keys.empty()) report.AddBulletList(context.changed_keys);
  report.WriteTo(out / "report.md");
  directory.Wrote("report.md");

  nlohmann::json summary;
  summary["tool"] = "forcesync";
  summary["rig"] = "wrist";
  summary["command_line"] = context.command_line;
  summary["changed_parameters"] = context.changed_keys;
  nlohmann::json runs = nlohmann::json::array();
  for (const WristStudyRun& r : study.runs) {
    nlohmann::json j{{"name", r.name}, {"reading", r.reading}, {"ran", r.ran}};
    if (!r.ran) j["error"] = r.error;
    if (r.ran) j["status"] = StatusJson(r.result.status);
    if (r.ran) j["rms_tau"] = Finite(r.result.torque.rms);
    runs.push_back(j);
  }
  summary["runs"] = runs;
  nlohmann::json bounds = nlohmann::json::array();
  for (const BoundCheck& c : outputs.checks)
    bounds.push_back({{"name", c.name},
                      {"bound", c.bound},
                      {"measured", c.measured},
                      {"pass", c.pass},
                      {"skipped", c.skipped}});
  summary["bounds"] = bounds;
  summary["all_bounds_hold"] = outputs.failed_checks == 0;
  bool all_completed = true;
  for (const WristStudyRun& r : study.runs) all_completed = all_completed && r.ok();
  summary["all_runs_completed"] = all_completed;
  summary["warnings"] = study.warnings;
  summary["omitted_runs"] = study.omitted;
  summary["jobs"] = context.jobs;
  summary["plots"] = {{"requested", plots},
                      {"written", plots && outputs.plot_error.empty()},
                      {"error", outputs.plot_error}};
  directory.Wrote("summary.json");
  outputs.removed = directory.RemoveStale();
  summary["files"] = directory.written();
  summary["removed_stale_files"] = outputs.removed;
  analysis::JsonSummary::WriteTo(summary, out / "summary.json");
  outputs.files = directory.written();
  outputs.summary = summary;
  return outputs;
}

}  // namespace forcesync::study
