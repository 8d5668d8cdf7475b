#include "rigs/wrist_study.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "config/value_text.h"
#include "diagrams/wrist_config.h"
#include "study/report_text.h"
#include "study/rig_study.h"
#include "study/run_output.h"

namespace forcesync::rigs {
namespace {

using analysis::GnuplotPlot;
using diagrams::AsWrist;
using diagrams::Scenario;
using diagrams::WristConfig;
using study::BoundCheck;
using study::Printf;
using study::ReportList;
using study::ReportNumber;
using study::StudyRun;

constexpr double kDegree = WristConfig::kDegree;
constexpr const char* kFigures = "Figures";

/// |τ| at the logged row nearest t.
double TorqueAt(const StudyRun& r, double t) {
  const systems::Logger& log = *r.result.trajectory;
  const int row = static_cast<int>(std::lround(t / r.config->loop.log_period));
  return std::abs(log.at(std::min(row, log.num_rows() - 1), log.ColumnIndex("tau")));
}

/// The first time θ comes within `tol` of `target` [s], or +inf.
double TimeWithin(const StudyRun& r, double target, double tol) {
  const std::vector<double> t = r.result.Column("t"), theta = r.result.Column("theta");
  for (size_t i = 0; i < t.size() && i < theta.size(); ++i)
    if (std::abs(theta[i] - target) < tol) return t[i];
  return std::numeric_limits<double>::infinity();
}

double Gamma(const StudyRun& r, const char* key) { return r.config->loop.laws.Number(key); }

}  // namespace

std::string WristStudy::title() const {
  return "forcesync: the wrist experiment (Li & Ge, Section 5.2) in simulation";
}

std::vector<std::string> WristStudy::introduction() const {
  return {
      "One wrist joint in joint space (angle θ, external torque τ), driven by a simulated Maxon "
      "EPOS2 in position mode, with the paper's experiment values (M_d = 0.01, C_d = 0.8, "
      "G_d = 0; γ = 0.06, 0.36, 0.01; NN p = 10, η = 1, μ = 0). docs/wrist_experiment.md derives "
      "every bound below. At the paper's gains γ C_d < 1, so the adaptive and network laws "
      "integrate the torque more weakly than damping control does and need more torque; the runs "
      "marked with another reading show the paper's claims where this model lets them hold."};
}

std::vector<study::StudyCase> WristStudy::Cases(const diagrams::RigConfig& base) const {
  const double c_d = base.loop.c_d;
  const double dt = base.loop.controller_period;
  const double nn_gamma = base.loop.laws.Number("nn.gamma");
  const auto make = study::StudyCase::Of;
  const std::string to_text = config::FormatNumber(2.0 / c_d);
  return {
      make(Scenario::kPointToPoint, "impedance", "", {}, "paper"),
      make(Scenario::kPointToPoint, "adaptive", "", {}, "paper"),
      make(Scenario::kPointToPoint, "adaptive", "-gamma-Cd-2", {{"adaptive.gamma", to_text}},
           "γ = 2/C_d (γ C_d = 2 > 1): where this model lets the adaptive law beat damping "
           "control"),
      make(Scenario::kPeriodic, "impedance", "", {}, "paper"),
      make(Scenario::kPeriodic, "learning", "", {}, "paper"),
      make(Scenario::kArbitrary, "impedance", "", {}, "paper"),
      make(Scenario::kArbitrary, "nn", "", {}, "paper"),
      make(Scenario::kArbitrary, "nn", "-gamma-0.25", {{"nn.gamma", "0.25"}},
           "γ = 0.25 (γ_eff C_d ≈ 1.8 > 1): the network needs less torque than damping control"),
      make(Scenario::kArbitrary, "nn", "-per-tick",
           {{"nn.gamma", config::FormatNumber(nn_gamma / dt)}},
           "γ/dt: the paper's γ = 0.01 applied once per controller tick"),
  };
}

std::vector<BoundCheck> WristStudy::Bounds(const study::Study& study) const {
  std::vector<BoundCheck> checks;
  auto add = [&](std::string name, std::string bound, std::vector<const StudyRun*> runs,
                 const std::function<void(BoundCheck&)>& judge) {
    checks.push_back(study::JudgeOverRuns(std::move(name), std::move(bound), runs, judge));
  };
  const StudyRun* p_imp = study.RunFor("point-to-point-impedance");
  const StudyRun* p_ada = study.RunFor("point-to-point-adaptive");
  const StudyRun* p_ada2 = study.RunFor("point-to-point-adaptive-gamma-Cd-2");
  const StudyRun* q_imp = study.RunFor("periodic-impedance");
  const StudyRun* q_lrn = study.RunFor("periodic-learning");
  const StudyRun* a_imp = study.RunFor("arbitrary-impedance");
  const StudyRun* a_nn = study.RunFor("arbitrary-nn");
  const StudyRun* a_nn2 = study.RunFor("arbitrary-nn-gamma-0.25");
  const StudyRun* a_tick = study.RunFor("arbitrary-nn-per-tick");
  const std::vector<const StudyRun*> all = study.All();

  // The drive: its position loop's stiffness η N k_t K_p ≈ 158 N m/rad against |τ| < 1 N m.
  add("every run: the drive tracks θ_r", "max |θ_r − θ| < 1e-3 rad", all, [&](BoundCheck& c) {
    double worst = 0;
    for (const StudyRun* r : all) worst = std::max(worst, r->result.Metric("max_tracking_error"));
    c.measured = ReportNumber(worst, "%.2g") + " rad";
    c.pass = worst < 1e-3;
  });
  add("every run: the motor current stays far from its limit", "max |i| < i_max / 5", all,
      [&](BoundCheck& c) {
        double worst = 0, limit = 1e300;
        for (const StudyRun* r : all) {
          worst = std::max(worst, r->result.Metric("max_abs_current"));
          limit = std::min(limit, AsWrist(*r->config).motion_regulator.current_limit / 5);
        }
        c.measured =
            ReportNumber(worst, "%.3f") + " A (limit/5 = " + ReportNumber(limit, "%.2f") + " A)";
        c.pass = worst < limit;
      });
  add("point to point, impedance: τ → 0",
      "|τ| < 0.01 N m for good before the move's end + 5 T_imp; |τ(end)| < 1e-6 N m", {p_imp},
      [&](BoundCheck& c) {
        const WristConfig& k = AsWrist(*p_imp->config);
        const double T_imp = (k.loop.c_d + k.loop.human.c_h) / k.loop.human.k_h;
        const auto& m = p_imp->result.force;
        c.measured =
            (m.settles ? ReportNumber(m.time_below, "%.2f") + " s" : std::string("never")) + "; " +
            ReportNumber(m.final_abs, "%.2g") + " N m";
        c.pass = m.settles && m.time_below < k.move_start + k.move_duration + 5 * T_imp &&
                 m.final_abs < 1e-6;
      });
  add("point to point, adaptive (paper's γ): τ → 0 at the predicted rate",
      "decay rate of |τ| over [4 s, end] within 25 % of k_h/(1/γ + c_h)", {p_ada},
      [&](BoundCheck& c) {
        const WristConfig& k = AsWrist(*p_ada->config);
        const double rate =
            k.loop.human.k_h / (1.0 / Gamma(*p_ada, "adaptive.gamma") + k.loop.human.c_h);
        const double end = k.EffectiveDuration();
        const double measured =
            std::log(TorqueAt(*p_ada, 4.0) / TorqueAt(*p_ada, end)) / (end - 4.0);
        c.measured = ReportNumber(measured, "%.3f") + " /s (predicted " +
                     ReportNumber(rate, "%.3f") + " /s)";
        c.pass = std::abs(measured - rate) <= 0.25 * rate;
      });
  add("point to point, adaptive (paper's γ): slower than impedance, since γ C_d < 1",
      "γ C_d < 1 and RMS τ > 3× impedance's", {p_ada, p_imp}, [&](BoundCheck& c) {
        const double gcd = Gamma(*p_ada, "adaptive.gamma") * p_ada->config->loop.c_d;
        const double ratio = p_ada->result.force.rms / p_imp->result.force.rms;
        c.measured =
            "γ C_d = " + ReportNumber(gcd, "%.3f") + "; RMS ratio " + ReportNumber(ratio, "%.2f");
        c.pass = gcd < 1 && ratio > 3;
      });
  add("point to point, adaptive at γ C_d = 2: faster than impedance",
      "peak and RMS τ < 0.75× impedance's; within 1° of the target ≥ 0.2 s earlier",
      {p_ada2, p_imp}, [&](BoundCheck& c) {
        const auto& a = p_ada2->result.force;
        const auto& i = p_imp->result.force;
        const double target = AsWrist(*p_ada2->config).target_angle;
        const double ta = TimeWithin(*p_ada2, target, kDegree);
        const double ti = TimeWithin(*p_imp, target, kDegree);
        c.measured = "peak " + ReportNumber(a.peak_abs, "%.3f") + " vs " +
                     ReportNumber(i.peak_abs, "%.3f") + " N m, RMS " + ReportNumber(a.rms, "%.4f") +
                     " vs " + ReportNumber(i.rms, "%.4f") + " N m, within 1° at " +
                     ReportNumber(ta, "%.2f") + " vs " + ReportNumber(ti, "%.2f") + " s";
        c.pass = a.peak_abs < 0.75 * i.peak_abs && a.rms < 0.75 * i.rms && ta < ti - 0.2;
      });
  add("periodic, learning: the first iteration is impedance control",
      "period-1 RMS within 1 % of impedance's", {q_lrn, q_imp}, [&](BoundCheck& c) {
        const auto& l = q_lrn->result.force.rms_per_period;
        const auto& i = q_imp->result.force.rms_per_period;
        if (l.empty() || i.empty()) {
          c.measured = "no whole period";
          return;
        }
        c.measured = ReportNumber(l[0], "%.4f") + " vs " + ReportNumber(i[0], "%.4f") + " N m";
        c.pass = std::abs(l[0] - i[0]) <= 0.01 * i[0];
      });
  add("periodic, learning: first-iteration peak comparable with the paper's ≈ 0.4 N m",
      "period-1 peak in (0.25, 0.5) N m", {q_lrn}, [&](BoundCheck& c) {
        const auto& p = q_lrn->result.peak_per_period;
        c.measured = p.empty() ? "no whole period" : ReportNumber(p[0], "%.3f") + " N m";
        c.pass = !p.empty() && p[0] > 0.25 && p[0] < 0.5;
      });
  add("periodic, learning: the torque falls iteration by iteration",
      "RMS τ per period strictly decreasing", {q_lrn}, [&](BoundCheck& c) {
        const auto& rms = q_lrn->result.force.rms_per_period;
        c.measured = ReportList(rms, "%.4f") + " N m";
        c.pass = rms.size() >= 2;
        for (size_t j = 1; j < rms.size(); ++j) c.pass = c.pass && rms[j] < rms[j - 1];
      });
  add("periodic, learning: below 0.1 N m by the 6th iteration, and below the contraction",
      "period-6 peak < 0.1 N m and < peak₁ (1 + γ k_h)⁻⁵", {q_lrn}, [&](BoundCheck& c) {
        const auto& p = q_lrn->result.peak_per_period;
        if (p.size() < 6) {
          c.measured = "only " + std::to_string(p.size()) + " whole periods";
          return;
        }
        const double contraction =
            p[0] *
            std::pow(1.0 + Gamma(*q_lrn, "learning.gamma") * q_lrn->config->loop.human.k_h, -5.0);
        c.measured = "peaks " + ReportList(p, "%.4f") + " N m (contraction " +
                     ReportNumber(contraction, "%.4f") + ")";
        c.pass = p[5] < 0.1 && p[5] < contraction;
      });
  add("periodic, impedance repeats itself", "RMS per period equal within 0.1 %", {q_imp},
      [&](BoundCheck& c) {
        const auto& rms = q_imp->result.force.rms_per_period;
        c.measured = ReportList(rms, "%.4f") + " N m";
        c.pass = !rms.empty();
        for (double v : rms) c.pass = c.pass && std::abs(v - rms[0]) <= 1e-3 * rms[0];
      });
  add("arbitrary, network (paper's γ): more torque than impedance, since γ_eff C_d < 1",
      "γ (1 + p) C_d < 1 and RMS τ > 2× impedance's", {a_nn, a_imp}, [&](BoundCheck& c) {
        const double bases = a_nn->config->loop.laws.Number("nn.bases");
        const double geff = Gamma(*a_nn, "nn.gamma") * (1 + bases) * a_nn->config->loop.c_d;
        const double ratio = a_nn->result.force.rms / a_imp->result.force.rms;
        c.measured = "γ (1 + p) C_d = " + ReportNumber(geff, "%.3f") + "; RMS ratio " +
                     ReportNumber(ratio, "%.2f");
        c.pass = geff < 1 && ratio > 2;
      });
  add("arbitrary, network at γ_eff C_d > 1: less torque than impedance",
      "RMS τ < 0.85× and peak < impedance's", {a_nn2, a_imp}, [&](BoundCheck& c) {
        const auto& n = a_nn2->result.force;
        const auto& i = a_imp->result.force;
        c.measured = "RMS " + ReportNumber(n.rms, "%.4f") + " vs " + ReportNumber(i.rms, "%.4f") +
                     " N m, peak " + ReportNumber(n.peak_abs, "%.3f") + " vs " +
                     ReportNumber(i.peak_abs, "%.3f") + " N m";
        c.pass = n.rms < 0.85 * i.rms && n.peak_abs < i.peak_abs;
      });
  add("arbitrary, network with γ per tick: far less torque than impedance",
      "RMS τ < 0.1× and peak < 0.2× impedance's", {a_tick, a_imp}, [&](BoundCheck& c) {
        const auto& n = a_tick->result.force;
        const auto& i = a_imp->result.force;
        c.measured = "RMS " + ReportNumber(n.rms, "%.4f") + " vs " + ReportNumber(i.rms, "%.4f") +
                     " N m, peak " + ReportNumber(n.peak_abs, "%.3f") + " vs " +
                     ReportNumber(i.peak_abs, "%.3f") + " N m";
        c.pass = n.rms < 0.1 * i.rms && n.peak_abs < 0.2 * i.peak_abs;
      });
  return checks;
}

std::vector<study::StudyFigure> WristStudy::Figures(const study::Study& study) const {
  std::vector<study::StudyFigure> figures;
  // Angle and torque, impedance vs each law.
  auto figure = [&](const std::string& file, const std::string& caption,
                    std::vector<const StudyRun*> runs, const std::string& scenario) {
    GnuplotPlot plot("Wrist, " + scenario);
    auto& top = plot.panel().SetXLabel("t [s]").SetYLabel("θ [°]").SetKey("bottom right");
    auto& bottom = plot.AddPanel().SetXLabel("t [s]").SetYLabel("τ [N m]");
    bool all = true;
    for (const StudyRun* r : runs) all = all && r != nullptr && r->plottable();
    if (all) {
      for (const StudyRun* r : runs) {
        const std::string label = r->name.substr(r->name.find('-', scenario.size()) + 1);
        study::AddRunSeries(top, r, label, "theta", GnuplotPlot::Style::kLines, "", 1 / kDegree);
        study::AddRunSeries(bottom, r, label, "tau");
      }
      study::AddRunSeries(top, runs.front(), "intention", "theta_h", GnuplotPlot::Style::kDashed,
                          "", 1 / kDegree);
      bottom.AddHorizontalLine(0.0);
    }
    figures.push_back(study::MakeStudyFigure(std::move(plot), file, caption, kFigures));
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
  return figures;
}

std::vector<std::string> WristStudy::FigureSections() const { return {kFigures}; }

}  // namespace forcesync::rigs
