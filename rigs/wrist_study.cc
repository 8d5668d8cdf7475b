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
      "every bound below.",
      "The experiment's claims are judged in the per-tick reading of γ (θ̂ ← θ̂ − γ Y τ once per "
      "controller tick, a continuous gain γ/dt: 60 and 10 at 1 kHz), the reading in which they "
      "can hold (§6), with the corrected ĉ_h law (estimator.c_h_law=corrected), a boundary layer "
      "φ = 0.05 N m on the sgn terms (robust.boundary_layer) and the projection of ĉ_h, k̂1, k̂2 "
      "onto a box of twice the modelled hand's c_h/k_h, k1/k_h, k2/k_h (robust.c_h_hat_max = "
      "0.1 s, k1_hat_max = 0.02, k2_hat_max = 0.01 s): without them the per-tick gains drive "
      "ĉ_h, k̂1, k̂2 into a limit cycle (point to point) or divergence (periodic; the learning "
      "law's ĉ_h reaches 1e3 s). The learning law adds a dead zone of 0.02 N m: its memory "
      "would otherwise accumulate the per-tick chatter of ĉ_h, k̂1, k̂2 period after period. "
      "Each of these runs is run again for 10× the paper's duration. "
      "The continuous reading (estimator.gamma_reading=continuous, the paper's laws as printed) "
      "is run beside them: there the adaptive and network laws need more torque than damping "
      "control (γ C_d < 1), the finding of §6."};
}

namespace {

/// The settings of the reading that reproduces the experiment (docs/wrist_experiment.md §6).
/// The learning law adds a dead zone: with ĉ_h, k̂1, k̂2 adapting at γ/dt = 360, their per-tick
/// chatter enters τ, which the memory of (20) accumulates period after period (the current grows
/// from 0.15 A to 1.2 A over 10× the paper's duration without it; bounded at ≈ 0.3 A with it).
std::vector<std::pair<std::string, std::string>> PerTickReading(double duration_factor,
                                                                const diagrams::RigConfig& base,
                                                                Scenario scenario) {
  std::vector<std::pair<std::string, std::string>> s = {
      {"estimator.gamma_reading", "per-tick"}, {"estimator.c_h_law", "corrected"},
      {"robust.boundary_layer", "0.05"},       {"robust.c_h_hat_max", "0.1"},
      {"robust.k1_hat_max", "0.02"},           {"robust.k2_hat_max", "0.01"}};
  if (scenario == Scenario::kPeriodic) s.emplace_back("robust.dead_zone", "0.02");
  if (duration_factor != 1.0) {
    std::unique_ptr<diagrams::RigConfig> c = base.Clone();  // its run.duration, or the scenario's
    c->loop.scenario = scenario;
    s.emplace_back("run.duration", config::FormatNumber(duration_factor * c->EffectiveDuration()));
  }
  return s;
}

constexpr const char* kPerTickNote =
    "per tick (γ/dt), corrected ĉ_h law, boundary layer 0.05 N m, projection |ĉ_h| ≤ 0.1 s, "
    "|k̂1| ≤ 0.02, |k̂2| ≤ 0.01 s";

/// max |τ| over the rows with t ≥ from.
double PeakAfter(const StudyRun& r, double from) {
  const std::vector<double> t = r.result.Column("t"), tau = r.result.Column("tau");
  double peak = 0;
  for (size_t i = 0; i < t.size() && i < tau.size(); ++i)
    if (t[i] >= from) peak = std::max(peak, std::abs(tau[i]));
  return peak;
}

bool StrictlyDecreasing(const std::vector<double>& v) {
  if (v.size() < 2) return false;
  for (size_t j = 1; j < v.size(); ++j)
    if (!(v[j] < v[j - 1])) return false;
  return true;
}

}  // namespace

std::vector<study::StudyCase> WristStudy::Cases(const diagrams::RigConfig& base) const {
  const auto make = study::StudyCase::Of;
  const std::vector<std::pair<std::string, std::string>> continuous = {
      {"estimator.gamma_reading", "continuous"}};
  constexpr const char* kContinuousNote =
      "continuous reading (dθ̂/dt = −γ Y τ), the paper's laws as printed";
  std::vector<study::StudyCase> cases;
  for (const auto& [scenario, law] :
       {std::pair{Scenario::kPointToPoint, "adaptive"}, std::pair{Scenario::kPeriodic, "learning"},
        std::pair{Scenario::kArbitrary, "nn"}}) {
    cases.push_back(make(scenario, "impedance", "", {}, "paper"));
    const std::string note =
        std::string(kPerTickNote) + (scenario == Scenario::kPeriodic ? ", dead zone 0.02 N m" : "");
    cases.push_back(make(scenario, law, "", PerTickReading(1.0, base, scenario), note));
    cases.push_back(make(scenario, law, "-10x", PerTickReading(10.0, base, scenario),
                         note + "; 10× the paper's duration"));
    cases.push_back(make(scenario, law, "-continuous", continuous, kContinuousNote));
  }
  return cases;
}

std::vector<BoundCheck> WristStudy::Bounds(const study::Study& study) const {
  study::BoundCollector<StudyRun> add;
  const StudyRun* p_imp = study.RunFor("point-to-point-impedance");
  const StudyRun* p_ada = study.RunFor("point-to-point-adaptive");
  const StudyRun* p_ada10 = study.RunFor("point-to-point-adaptive-10x");
  const StudyRun* p_con = study.RunFor("point-to-point-adaptive-continuous");
  const StudyRun* q_imp = study.RunFor("periodic-impedance");
  const StudyRun* q_lrn = study.RunFor("periodic-learning");
  const StudyRun* q_lrn10 = study.RunFor("periodic-learning-10x");
  const StudyRun* q_con = study.RunFor("periodic-learning-continuous");
  const StudyRun* a_imp = study.RunFor("arbitrary-impedance");
  const StudyRun* a_nn = study.RunFor("arbitrary-nn");
  const StudyRun* a_nn10 = study.RunFor("arbitrary-nn-10x");
  const StudyRun* a_con = study.RunFor("arbitrary-nn-continuous");
  const std::vector<const StudyRun*> all = study.All();

  // The drive: its position loop (η N k_t K_p ≈ 158 N m/rad) follows θ_r closely enough that its
  // lag, felt through the hand, costs less than half the torque threshold: k_h e < threshold / 2
  // (2.5e-3 rad at the defaults). The per-tick laws move θ_r fastest (up to 25 rad/s in the
  // learning law's first period), which is where the lag is largest.
  add("every run: the drive tracks θ_r", "max |θ_r − θ| < threshold / (2 k_h)", all,
      [&](BoundCheck& c) {
        double worst = 0, limit = 1e300;
        for (const StudyRun* r : all) {
          worst = std::max(worst, r->result.Metric("max_tracking_error"));
          limit = std::min(limit,
                           r->config->loop.metrics_threshold / (2.0 * r->config->loop.human.k_h));
        }
        c.measured =
            ReportNumber(worst, "%.2g") + " rad (bound " + ReportNumber(limit, "%.2g") + " rad)";
        c.pass = worst < limit;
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

  // Point to point.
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
  // Once the intention stops, x̂_h closes the gap at the adaptive rate k_h/(1/γ_c + c_h) with the
  // continuous gain γ_c = γ/dt (§5), far faster than damping control's 1/T_imp.
  add("point to point, adaptive per tick (γ = 0.06): the torque goes to zero, settled",
      "|τ(end)| < 5 % of its peak; |τ| < 0.01 N m for good before the move's end + 5 T_ad, "
      "T_ad = (1/γ_c + c_h)/k_h",
      {p_ada}, [&](BoundCheck& c) {
        const WristConfig& k = AsWrist(*p_ada->config);
        const double gamma_c = k.loop.law_options.ContinuousGain(Gamma(*p_ada, "adaptive.gamma"),
                                                                 k.loop.controller_period);
        const double T_ad = (1.0 / gamma_c + k.loop.human.c_h) / k.loop.human.k_h;
        const double deadline = k.move_start + k.move_duration + 5 * T_ad;
        const auto& m = p_ada->result.force;
        c.measured = "|τ(end)| = " + ReportNumber(m.final_abs, "%.2g") + " N m of a peak " +
                     ReportNumber(m.peak_abs, "%.3f") + " N m; settled at " +
                     (m.settles ? ReportNumber(m.time_below, "%.2f") + " s" : "never") +
                     " (deadline " + ReportNumber(deadline, "%.2f") + " s)";
        c.pass = m.final_abs < 0.05 * m.peak_abs && m.settles && m.time_below < deadline;
      });
  add("point to point, adaptive per tick: less torque than impedance, the joint at the target "
      "as with impedance",
      "RMS and peak τ < impedance's; |θ(end) − target| < 1° and within 1° no later than "
      "impedance",
      {p_ada, p_imp}, [&](BoundCheck& c) {
        const auto& a = p_ada->result.force;
        const auto& i = p_imp->result.force;
        const double target = AsWrist(*p_ada->config).target_angle;
        const double ta = TimeWithin(*p_ada, target, kDegree);
        const double ti = TimeWithin(*p_imp, target, kDegree);
        const std::vector<double> theta = p_ada->result.Column("theta");
        const double end_error = theta.empty() ? 1e300 : std::abs(theta.back() - target);
        c.measured = "RMS " + ReportNumber(a.rms, "%.4f") + " vs " + ReportNumber(i.rms, "%.4f") +
                     " N m, peak " + ReportNumber(a.peak_abs, "%.3f") + " vs " +
                     ReportNumber(i.peak_abs, "%.3f") + " N m; within 1° at " +
                     ReportNumber(ta, "%.2f") + " vs " + ReportNumber(ti, "%.2f") +
                     " s, final error " + ReportNumber(end_error / kDegree, "%.2g") + "°";
        c.pass = a.rms < i.rms && a.peak_abs < i.peak_abs && end_error < kDegree && ta <= ti;
      });
  add("point to point, adaptive continuous (γ = 0.06): slower than impedance, since γ C_d < 1",
      "γ C_d < 1 and RMS τ > 3× impedance's", {p_con, p_imp}, [&](BoundCheck& c) {
        const double gcd = Gamma(*p_con, "adaptive.gamma") * p_con->config->loop.c_d;
        const double ratio = p_con->result.force.rms / p_imp->result.force.rms;
        c.measured =
            "γ C_d = " + ReportNumber(gcd, "%.3f") + "; RMS ratio " + ReportNumber(ratio, "%.2f");
        c.pass = gcd < 1 && ratio > 3;
      });
  add("point to point, adaptive continuous: τ → 0 at the predicted rate",
      "decay rate of |τ| over [4 s, end] within 25 % of k_h/(1/γ + c_h)", {p_con},
      [&](BoundCheck& c) {
        const WristConfig& k = AsWrist(*p_con->config);
        const double rate =
            k.loop.human.k_h / (1.0 / Gamma(*p_con, "adaptive.gamma") + k.loop.human.c_h);
        const double end = k.EffectiveDuration();
        const double measured =
            std::log(TorqueAt(*p_con, 4.0) / TorqueAt(*p_con, end)) / (end - 4.0);
        c.measured = ReportNumber(measured, "%.3f") + " /s (predicted " +
                     ReportNumber(rate, "%.3f") + " /s)";
        c.pass = std::abs(measured - rate) <= 0.25 * rate;
      });

  // Periodic: the learning law, in both readings (its memory is per sample in both).
  add("periodic, impedance repeats itself", "RMS per period equal within 0.1 %", {q_imp},
      [&](BoundCheck& c) {
        const auto& rms = q_imp->result.force.rms_per_period;
        c.measured = ReportList(rms, "%.4f") + " N m";
        c.pass = !rms.empty();
        for (double v : rms) c.pass = c.pass && std::abs(v - rms[0]) <= 1e-3 * rms[0];
      });
  for (const StudyRun* run : {q_lrn, q_con}) {
    const std::string which =
        run == q_lrn ? "periodic, learning per tick (γ = 0.36)" : "periodic, learning continuous";
    add(which + ": ≈ 0.4 N m in the first iteration", "period-1 peak in (0.25, 0.5) N m", {run},
        [run](BoundCheck& c) {
          const auto& p = run->result.peak_per_period;
          c.measured = p.empty() ? "no whole period" : ReportNumber(p[0], "%.3f") + " N m";
          c.pass = !p.empty() && p[0] > 0.25 && p[0] < 0.5;
        });
    add(which + ": falling iteration by iteration, < 0.1 N m by the 6th",
        "peak and RMS τ per period strictly decreasing; period-6 peak < 0.1 N m", {run},
        [run](BoundCheck& c) {
          const auto& p = run->result.peak_per_period;
          const auto& rms = run->result.force.rms_per_period;
          c.measured =
              "peaks " + ReportList(p, "%.4f") + " N m, RMS " + ReportList(rms, "%.4f") + " N m";
          c.pass = p.size() >= 6 && StrictlyDecreasing(p) && StrictlyDecreasing(rms) && p[5] < 0.1;
        });
  }

  // Arbitrary.
  add("arbitrary, network per tick (γ = 0.01, p = 10): less torque than impedance, a residual "
      "of at most the paper's 0.1 N m",
      "RMS τ < impedance's; max |τ| after the first second < 0.1 N m", {a_nn, a_imp},
      [&](BoundCheck& c) {
        const auto& n = a_nn->result.force;
        const auto& i = a_imp->result.force;
        const double residual = PeakAfter(*a_nn, 1.0);
        c.measured = "RMS " + ReportNumber(n.rms, "%.4f") + " vs " + ReportNumber(i.rms, "%.4f") +
                     " N m; max |τ| after 1 s " + ReportNumber(residual, "%.3f") + " N m";
        c.pass = n.rms < i.rms && residual < 0.1;
      });
  add("arbitrary, network continuous (γ = 0.01): more torque than impedance, since γ_eff C_d < 1",
      "γ (1 + p) C_d < 1 and RMS τ > 2× impedance's", {a_con, a_imp}, [&](BoundCheck& c) {
        const double bases = a_con->config->loop.laws.Number("nn.bases");
        const double geff = Gamma(*a_con, "nn.gamma") * (1 + bases) * a_con->config->loop.c_d;
        const double ratio = a_con->result.force.rms / a_imp->result.force.rms;
        c.measured = "γ (1 + p) C_d = " + ReportNumber(geff, "%.3f") + "; RMS ratio " +
                     ReportNumber(ratio, "%.2f");
        c.pass = geff < 1 && ratio > 2;
      });

  // 10× the paper's duration, per tick: bounded (no growth of the torque, the estimates in their
  // box, the run reaching its end). Growth would show as a larger peak late in the run.
  for (const auto& [long_run, short_run] :
       {std::pair{p_ada10, p_ada}, std::pair{q_lrn10, q_lrn}, std::pair{a_nn10, a_nn}}) {
    const std::string label = long_run != nullptr ? long_run->name : "10x";
    add(label + ": bounded for 10× the paper's duration",
        "reaches its end; max |τ| over its last 90 % ≤ the 1× run's peak; |x̂_h| < 1 rad",
        {long_run, short_run}, [long_run, short_run](BoundCheck& c) {
          const double end = long_run->config->EffectiveDuration();
          const double late = PeakAfter(*long_run, 0.1 * end);
          const double peak = short_run->result.force.peak_abs;
          const std::vector<double> xh = long_run->result.Column("xh_hat");
          double xh_max = 0;
          for (double v : xh) xh_max = std::max(xh_max, std::abs(v));
          const bool reached = long_run->result.status.ok();
          c.measured = std::string(reached ? "reached " : "stopped at ") +
                       ReportNumber(long_run->result.status.time, "%.0f") + " s; late max |τ| " +
                       ReportNumber(late, "%.3f") + " vs peak " + ReportNumber(peak, "%.3f") +
                       " N m; max |x̂_h| " + ReportNumber(xh_max, "%.3f") + " rad";
          c.pass = reached && late <= peak && xh_max < 1.0;
        });
  }
  return std::move(add.checks);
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
         "Point to point (≈ 25°): impedance, adaptive per tick and continuous (cf. Figs. 14–15)",
         {study.Find("point-to-point-impedance"), study.Find("point-to-point-adaptive"),
          study.Find("point-to-point-adaptive-continuous")},
         "point-to-point");
  figure("wrist_periodic.png",
         "Periodic (every 12.6 s): impedance vs the learning law per tick and continuous "
         "(cf. Figs. 16–17)",
         {study.Find("periodic-impedance"), study.Find("periodic-learning"),
          study.Find("periodic-learning-continuous")},
         "periodic");
  figure("wrist_arbitrary.png",
         "Arbitrary: impedance vs the network per tick and continuous (cf. Figs. 18–19)",
         {study.Find("arbitrary-impedance"), study.Find("arbitrary-nn"),
          study.Find("arbitrary-nn-continuous")},
         "arbitrary");
  return figures;
}

std::vector<std::string> WristStudy::FigureSections() const { return {kFigures}; }

}  // namespace forcesync::rigs
