#include "rigs/arm_study.h"

#include <cmath>

#include "control/intention_law.h"
#include "diagrams/arm_config.h"
#include "study/report_text.h"
#include "study/rig_study.h"
#include "study/run_output.h"

namespace forcesync::rigs {
namespace {

using analysis::GnuplotPlot;
using diagrams::Scenario;
using study::BoundCheck;
using study::Printf;
using study::ReportList;
using study::ReportNumber;
using study::StudyRun;
using Style = GnuplotPlot::Style;

constexpr const char* kPointToPoint = "Point-to-point motion (Figs. 4–8)";
constexpr const char* kPeriodic = "Periodic motion (Figs. 9–10, learning per iteration)";
constexpr const char* kArbitrary = "Arbitrary motion (Figs. 11–12)";

std::string Method(const StudyRun* run) { return run ? run->spec.law : "?"; }

/// The intention x_h from whichever run has it.
void AddIntention(GnuplotPlot::Panel& panel, const StudyRun* a, const StudyRun* b) {
  const StudyRun* source = a && a->plottable() ? a : (b && b->plottable() ? b : nullptr);
  if (source) study::AddRunSeries(panel, source, "x_h (intention)", "xh", Style::kDashed);
}

}  // namespace

std::string ArmStudy::title() const {
  return "forcesync: the simulation study of Li & Ge (Section 5.1)";
}

std::vector<std::string> ArmStudy::introduction() const {
  return {
      "Six closed-loop runs of the force-tracking controller: point-to-point (impedance vs "
      "adaptive law (18), 15 s), periodic (impedance vs learning law (20), 20 s) and arbitrary "
      "motion (impedance vs RBF-network law (21), 4 s). Each run's trajectory.csv and "
      "summary.json are in the directory named after it; the command line and the wall times "
      "are at the end. Bounds of docs/equations.md §8 and docs/controller_recipe.md §8."};
}

std::vector<study::StudyCase> ArmStudy::Cases(const diagrams::RigConfig&) const {
  std::vector<study::StudyCase> cases;
  for (const auto& [scenario, law] : {std::pair{Scenario::kPointToPoint, "impedance"},
                                      {Scenario::kPointToPoint, "adaptive"},
                                      {Scenario::kPeriodic, "impedance"},
                                      {Scenario::kPeriodic, "learning"},
                                      {Scenario::kArbitrary, "impedance"},
                                      {Scenario::kArbitrary, "nn"}}) {
    cases.push_back(study::StudyCase::Of(scenario, law));
  }
  return cases;
}

std::vector<BoundCheck> ArmStudy::Bounds(const study::Study& study) const {
  study::BoundCollector<StudyRun> add;
  const StudyRun* p_imp = study.RunFor("point-to-point-impedance");
  const StudyRun* p_ada = study.RunFor("point-to-point-adaptive");
  const StudyRun* q_imp = study.RunFor("periodic-impedance");
  const StudyRun* q_lrn = study.RunFor("periodic-learning");
  const StudyRun* a_imp = study.RunFor("arbitrary-impedance");
  const StudyRun* a_nn = study.RunFor("arbitrary-nn");

  for (const StudyRun* r : {p_imp, p_ada}) {
    const std::string method = r ? r->spec.law : "?";
    add("point-to-point f(0), " + method, "−2.58 ± 0.05 N", {r}, [r](BoundCheck& c) {
      const double f0 = r->result.force.initial_value;
      c.measured = ReportNumber(f0, "%.4f") + " N";
      c.pass = std::abs(f0 - (-2.58)) <= 0.05;
    });
  }
  auto final_name = [](const StudyRun* r, const std::string& method) {
    return method + " |f(" +
           (r && r->config ? ReportNumber(r->config->EffectiveDuration(), "%g")
                           : std::string("end")) +
           " s)|";
  };
  add("point-to-point " + final_name(p_imp, "impedance"), "0.01 – 0.025 N", {p_imp},
      [p_imp](BoundCheck& c) {
        const double v = p_imp->result.force.final_abs;
        c.measured = ReportNumber(v, "%.5f") + " N";
        c.pass = v >= 0.01 && v <= 0.025;
      });
  add("point-to-point " + final_name(p_ada, "adaptive"), "< 0.002 N", {p_ada},
      [p_ada](BoundCheck& c) {
        const double v = p_ada->result.force.final_abs;
        c.measured = ReportNumber(v, "%.6f") + " N";
        c.pass = v < 0.002;
      });
  add("settling time (|f| < 0.1 N) adaptive vs impedance", "adaptive ≤ 0.75 × impedance",
      {p_imp, p_ada}, [p_imp, p_ada](BoundCheck& c) {
        const auto& fi = p_imp->result.force;
        const auto& fa = p_ada->result.force;
        if (!fi.settles || !fa.settles) {
          c.measured = std::string(fi.settles ? "" : "impedance never settles ") +
                       (fa.settles ? "" : "adaptive never settles");
          c.pass = false;
          return;
        }
        const double ratio = fa.time_below / fi.time_below;
        c.measured = ReportNumber(fa.time_below, "%.3f") + " s / " +
                     ReportNumber(fi.time_below, "%.3f") + " s = " + ReportNumber(ratio, "%.3f");
        c.pass = ratio <= 0.75;
      });
  for (const StudyRun* r : {p_imp, p_ada}) {
    const std::string method = r ? r->spec.law : "?";
    add("point-to-point max joint error, " + method, "< 5e-3 rad", {r}, [r](BoundCheck& c) {
      const double v = r->result.Metric("max_joint_error");
      c.measured = ReportNumber(v, "%.3g") + " rad";
      c.pass = v < 5e-3;
    });
  }
  add("learning RMS |f| per period", "decreasing", {q_lrn}, [q_lrn](BoundCheck& c) {
    const auto& rms = q_lrn->result.force.rms_per_period;
    c.measured = rms.empty() ? "no whole period" : ReportList(rms) + " N";
    c.pass = rms.size() >= 2;
    for (size_t i = 1; i < rms.size(); ++i) c.pass = c.pass && rms[i] < rms[i - 1];
  });
  add("learning RMS, 5th period vs 1st", "5th ≤ 12 % of 1st", {q_lrn}, [q_lrn](BoundCheck& c) {
    const auto& rms = q_lrn->result.force.rms_per_period;
    if (rms.size() < 5) {
      c.measured = "only " + std::to_string(rms.size()) + " whole periods";
      c.pass = false;
      return;
    }
    const double ratio = rms[4] / rms[0];
    c.measured = ReportNumber(rms[4], "%.3f") + " / " + ReportNumber(rms[0], "%.3f") +
                 " N = " + ReportNumber(100 * ratio, "%.1f") + " %";
    c.pass = ratio <= 0.12;
  });
  add("periodic impedance RMS |f| per period", "> 3 N each", {q_imp}, [q_imp](BoundCheck& c) {
    const auto& rms = q_imp->result.force.rms_per_period;
    c.measured = rms.empty() ? "no whole period" : ReportList(rms) + " N";
    c.pass = !rms.empty();
    for (double v : rms) c.pass = c.pass && v > 3.0;
  });
  add("arbitrary impedance peak |f|", "4.8 – 5.8 N", {a_imp}, [a_imp](BoundCheck& c) {
    const double v = a_imp->result.force.peak_abs;
    c.measured = ReportNumber(v, "%.3f") + " N";
    c.pass = v >= 4.8 && v <= 5.8;
  });
  add("arbitrary RMS |f|, NN vs impedance", "NN ≤ 40 % of impedance", {a_imp, a_nn},
      [a_imp, a_nn](BoundCheck& c) {
        const double ri = a_imp->result.force.rms, rn = a_nn->result.force.rms;
        const double ratio = rn / ri;
        c.measured = ReportNumber(rn, "%.3f") + " / " + ReportNumber(ri, "%.3f") +
                     " N = " + ReportNumber(100 * ratio, "%.1f") + " %";
        c.pass = ratio <= 0.40;
      });
  return std::move(add.checks);
}

std::vector<study::StudyFigure> ArmStudy::Figures(const study::Study& study) const {
  std::vector<study::StudyFigure> figures;
  auto write = [&](GnuplotPlot& plot, const std::string& file, const std::string& caption,
                   const char* section) {
    figures.push_back(study::MakeStudyFigure(std::move(plot), file, caption, section));
  };
  const StudyRun* p_imp = study.Find("point-to-point-impedance");
  const StudyRun* p_ada = study.Find("point-to-point-adaptive");
  const StudyRun* q_imp = study.Find("periodic-impedance");
  const StudyRun* q_lrn = study.Find("periodic-learning");
  const StudyRun* a_imp = study.Find("arbitrary-impedance");
  const StudyRun* a_nn = study.Find("arbitrary-nn");
  const diagrams::ArmConfig defaults;
  auto arm_of = [&](const StudyRun* r) -> const diagrams::ArmConfig& {
    return r && r->config ? diagrams::AsArm(*r->config) : defaults;
  };

  // Positions vs the intention, with the distance to it below.
  auto position = [&](const StudyRun* base, const StudyRun* method, const std::string& file,
                      const std::string& title, const std::string& caption, const char* section) {
    GnuplotPlot plot(title);
    auto& top =
        plot.panel().SetXLabel("t [s]").SetYLabel("x [m]").SetKey("bottom right opaque box");
    study::AddRunSeries(top, base, "x, " + Method(base), "x");
    study::AddRunSeries(top, method, "x, " + Method(method), "x");
    AddIntention(top, base, method);
    auto& bottom = plot.AddPanel().SetXLabel("t [s]").SetYLabel("x − x_h [m]");
    study::AddRunSeries(bottom, base, Method(base), "x", Style::kLines, "xh");
    study::AddRunSeries(bottom, method, Method(method), "x", Style::kLines, "xh");
    bottom.AddHorizontalLine(0.0);
    write(plot, file, caption, section);
  };
  // The interaction force, linear and |f| on a log scale with the 0.1 N threshold.
  auto force = [&](const StudyRun* base, const StudyRun* method, const std::string& file,
                   const std::string& title, const std::string& caption, const char* section) {
    GnuplotPlot plot(title);
    auto& top = plot.panel().SetXLabel("t [s]").SetYLabel("f [N]");
    study::AddRunSeries(top, base, Method(base), "f");
    study::AddRunSeries(top, method, Method(method), "f");
    top.AddHorizontalLine(0.0);
    auto& bottom = plot.AddPanel().SetXLabel("t [s]").SetYLabel("|f| [N]").SetLogY().SetKey(
        "top right opaque box");
    study::AddAbsSeries(bottom, base, Method(base), "f");
    study::AddAbsSeries(bottom, method, Method(method), "f");
    bottom.AddHorizontalLine(0.1, "0.1 N");
    write(plot, file, caption, section);
  };

  position(p_imp, p_ada, "fig04_position_point_to_point.png",
           "Fig. 4: point-to-point, tip position x and intention x_h",
           Printf("Fig. 4 — point-to-point: tip position of impedance and adaptive control "
                  "against the intention x_h = %g m (below: x − x_h).",
                  arm_of(p_ada).target),
           kPointToPoint);
  force(p_imp, p_ada, "fig05_force_point_to_point.png", "Fig. 5: point-to-point, interaction force",
        "Fig. 5 — point-to-point: interaction force f (below: |f| on a log scale with the 0.1 N "
        "threshold).",
        kPointToPoint);
  {
    GnuplotPlot plot("Fig. 6: point-to-point, estimates of the adaptive law (18)");
    auto& top = plot.panel().SetXLabel("t [s]").SetYLabel("x̂_h [m]").SetKey("bottom right");
    study::AddRunSeries(top, p_ada, "x̂_h", "xh_hat");
    study::AddRunSeries(top, p_ada, "x_h", "xh", Style::kDashed);
    auto& bottom = plot.AddPanel().SetXLabel("t [s]").SetYLabel("estimate");
    study::AddRunSeries(bottom, p_ada, "ĉ_h", "ch_hat");
    study::AddRunSeries(bottom, p_ada, "k̂1", "k1_hat");
    study::AddRunSeries(bottom, p_ada, "k̂2", "k2_hat");
    bottom.AddHorizontalLine(0.0);
    write(plot, "fig06_estimates_point_to_point.png",
          "Fig. 6 — point-to-point, adaptive law: x̂_h against x_h; ĉ_h, k̂1, k̂2.", kPointToPoint);
  }
  {
    GnuplotPlot plot("Fig. 7: point-to-point, joint tracking error");
    auto& e1 = plot.panel().SetXLabel("t [s]").SetYLabel("e1 [rad]");
    study::AddRunSeries(e1, p_imp, Method(p_imp), "e1");
    study::AddRunSeries(e1, p_ada, Method(p_ada), "e1");
    auto& e2 = plot.AddPanel().SetXLabel("t [s]").SetYLabel("e2 [rad]");
    study::AddRunSeries(e2, p_imp, Method(p_imp), "e2");
    study::AddRunSeries(e2, p_ada, Method(p_ada), "e2");
    write(plot, "fig07_joint_error_point_to_point.png",
          "Fig. 7 — point-to-point: joint tracking errors e1, e2 of the inner loop.",
          kPointToPoint);
  }
  {
    GnuplotPlot plot("Fig. 8: point-to-point, inner-loop parameter estimates Υ̂");
    auto& top = plot.panel().SetTitle("adaptive").SetXLabel("t [s]").SetYLabel("Υ̂");
    auto& bottom = plot.AddPanel().SetTitle("impedance").SetXLabel("t [s]").SetYLabel("Υ̂");
    for (int i = 1; i <= 3; ++i) {
      const std::string col = "upsilon" + std::to_string(i);
      study::AddRunSeries(top, p_ada, "Υ̂" + std::to_string(i), col);
      study::AddRunSeries(bottom, p_imp, "Υ̂" + std::to_string(i), col);
    }
    write(plot, "fig08_inner_parameters_point_to_point.png",
          "Fig. 8 — point-to-point: inner-loop parameter estimates Υ̂ (adaptive above, impedance "
          "below).",
          kPointToPoint);
  }
  {
    const diagrams::ArmConfig& c = arm_of(q_lrn);
    position(q_imp, q_lrn, "fig09_position_periodic.png",
             "Fig. 9: periodic, tip position x and intention x_h",
             Printf("Fig. 9 — periodic: tip position of impedance and learning control "
                    "against x_h = %g + %g sin(%g t) (below: x − x_h).",
                    c.mean, c.amplitude, c.omega),
             kPeriodic);
  }
  force(q_imp, q_lrn, "fig10_force_periodic.png", "Fig. 10: periodic, interaction force",
        "Fig. 10 — periodic: interaction force f.", kPeriodic);
  {
    GnuplotPlot plot("Periodic: RMS force per period (learning iteration)");
    auto& panel = plot.panel()
                      .SetXLabel("period (iteration)")
                      .SetYLabel("RMS f [N]")
                      .SetLogY()
                      .SetKey("bottom left");
    for (const StudyRun* r : {q_imp, q_lrn}) {
      if (r == nullptr || !r->ran || r->result.force.rms_per_period.empty()) continue;
      std::vector<double> k, v = r->result.force.rms_per_period;
      for (size_t i = 0; i < v.size(); ++i) k.push_back(static_cast<double>(i + 1));
      panel.AddSeries(Method(r), k, v, Style::kLinesPoints);
    }
    if (!panel.series().empty())
      panel.SetXRange(0.5, static_cast<double>(panel.series().front().x.size()) + 0.5);
    write(plot, "fig10b_rms_per_period_periodic.png",
          Printf("Learning per iteration — periodic: RMS force over each period T = %g s, both "
                 "methods (log scale).",
                 control::EffectiveLearningPeriod(arm_of(q_lrn).LawContextOf())),
          kPeriodic);
  }
  position(a_imp, a_nn, "fig11_position_arbitrary.png",
           "Fig. 11: arbitrary motion, tip position x and intention x_h",
           "Fig. 11 — arbitrary: tip position of impedance and NN control against x_h (below: "
           "x − x_h).",
           kArbitrary);
  force(a_imp, a_nn, "fig12_force_arbitrary.png", "Fig. 12: arbitrary motion, interaction force",
        "Fig. 12 — arbitrary: interaction force f.", kArbitrary);
  return figures;
}

std::vector<std::string> ArmStudy::FigureSections() const {
  return {kPointToPoint, kPeriodic, kArbitrary};
}

}  // namespace forcesync::rigs
