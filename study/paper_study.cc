#include "study/paper_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <mutex>
#include <new>
#include <string>
#include <thread>

#include "analysis/gnuplot_plot.h"
#include "analysis/json_summary.h"
#include "analysis/markdown_report.h"
#include "analysis/write_plots.h"
#include "diagrams/paper_loop.h"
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

std::string Number(double v, const char* format = "%.4g") {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return Printf(format, v);
}

std::string List(const std::vector<double>& v, const char* format = "%.3f") {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + Number(x, format);
  return s.empty() ? "—" : s;
}

/// The six runs in the study's order.
constexpr std::pair<Scenario, Controller> kCases[] = {
    {Scenario::kPointToPoint, Controller::kImpedance},
    {Scenario::kPointToPoint, Controller::kAdaptive},
    {Scenario::kPeriodic, Controller::kImpedance},
    {Scenario::kPeriodic, Controller::kLearning},
    {Scenario::kArbitrary, Controller::kImpedance},
    {Scenario::kArbitrary, Controller::kNn}};

std::string RunName(Scenario scenario, Controller controller) {
  return std::string(diagrams::ToString(scenario)) + "-" +
         std::string(diagrams::ToString(controller));
}

}  // namespace

const StudyRun* Study::Find(Scenario scenario, Controller controller) const {
  for (const StudyRun& r : runs)
    if (r.config.scenario == scenario && r.config.controller == controller) return &r;
  return nullptr;
}

std::vector<BoundCheck> EvaluateBounds(const Study& study) {
  std::vector<BoundCheck> checks;
  // A run --cases left out stands in as a placeholder, so that its bounds are skipped, not failed.
  std::deque<StudyRun> placeholders;
  auto find = [&](Scenario scenario, Controller controller) -> const StudyRun* {
    if (const StudyRun* r = study.Find(scenario, controller)) return r;
    const std::string name = RunName(scenario, controller);
    if (std::find(study.omitted.begin(), study.omitted.end(), name) == study.omitted.end())
      return nullptr;
    StudyRun& placeholder = placeholders.emplace_back();
    placeholder.name = name;
    placeholder.error = kNotInCases;
    return &placeholder;
  };
  // Adds a check over the given runs; `judge` fills measured and pass when all of them completed.
  auto add = [&](std::string name, std::string bound, std::vector<const StudyRun*> runs,
                 const std::function<void(BoundCheck&)>& judge) {
    checks.push_back(JudgeOverRuns(std::move(name), std::move(bound), runs, judge));
  };
  const StudyRun* p_imp = find(Scenario::kPointToPoint, Controller::kImpedance);
  const StudyRun* p_ada = find(Scenario::kPointToPoint, Controller::kAdaptive);
  const StudyRun* q_imp = find(Scenario::kPeriodic, Controller::kImpedance);
  const StudyRun* q_lrn = find(Scenario::kPeriodic, Controller::kLearning);
  const StudyRun* a_imp = find(Scenario::kArbitrary, Controller::kImpedance);
  const StudyRun* a_nn = find(Scenario::kArbitrary, Controller::kNn);

  for (const StudyRun* r : {p_imp, p_ada}) {
    const std::string method = r ? std::string(diagrams::ToString(r->config.controller)) : "?";
    add("point-to-point f(0), " + method, "−2.58 ± 0.05 N", {r}, [r](BoundCheck& c) {
      const double f0 = r->result.force.initial_value;
      c.measured = Number(f0, "%.4f") + " N";
      c.pass = std::abs(f0 - (-2.58)) <= 0.05;
    });
  }
  auto final_name = [](const StudyRun* r, const std::string& method) {
    return method + " |f(" + (r ? Number(r->config.EffectiveDuration(), "%g") : "end") + " s)|";
  };
  add("point-to-point " + final_name(p_imp, "impedance"), "0.01 – 0.025 N", {p_imp},
      [p_imp](BoundCheck& c) {
        const double v = p_imp->result.force.final_abs;
        c.measured = Number(v, "%.5f") + " N";
        c.pass = v >= 0.01 && v <= 0.025;
      });
  add("point-to-point " + final_name(p_ada, "adaptive"), "< 0.002 N", {p_ada},
      [p_ada](BoundCheck& c) {
        const double v = p_ada->result.force.final_abs;
        c.measured = Number(v, "%.6f") + " N";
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
        c.measured = Number(fa.time_below, "%.3f") + " s / " + Number(fi.time_below, "%.3f") +
                     " s = " + Number(ratio, "%.3f");
        c.pass = ratio <= 0.75;
      });
  for (const StudyRun* r : {p_imp, p_ada}) {
    const std::string method = r ? std::string(diagrams::ToString(r->config.controller)) : "?";
    add("point-to-point max joint error, " + method, "< 5e-3 rad", {r}, [r](BoundCheck& c) {
      const double v = r->result.max_joint_error;
      c.measured = Number(v, "%.3g") + " rad";
      c.pass = v < 5e-3;
    });
  }
  add("learning RMS |f| per period", "decreasing", {q_lrn}, [q_lrn](BoundCheck& c) {
    const auto& rms = q_lrn->result.force.rms_per_period;
    c.measured = rms.empty() ? "no whole period" : List(rms) + " N";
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
    c.measured = Number(rms[4], "%.3f") + " / " + Number(rms[0], "%.3f") +
                 " N = " + Number(100 * ratio, "%.1f") + " %";
    c.pass = ratio <= 0.12;
  });
  add("periodic impedance RMS |f| per period", "> 3 N each", {q_imp}, [q_imp](BoundCheck& c) {
    const auto& rms = q_imp->result.force.rms_per_period;
    c.measured = rms.empty() ? "no whole period" : List(rms) + " N";
    c.pass = !rms.empty();
    for (double v : rms) c.pass = c.pass && v > 3.0;
  });
  add("arbitrary impedance peak |f|", "4.8 – 5.8 N", {a_imp}, [a_imp](BoundCheck& c) {
    const double v = a_imp->result.force.peak_abs;
    c.measured = Number(v, "%.3f") + " N";
    c.pass = v >= 4.8 && v <= 5.8;
  });
  add("arbitrary RMS |f|, NN vs impedance", "NN ≤ 40 % of impedance", {a_imp, a_nn},
      [a_imp, a_nn](BoundCheck& c) {
        const double ri = a_imp->result.force.rms, rn = a_nn->result.force.rms;
        const double ratio = rn / ri;
        c.measured = Number(rn, "%.3f") + " / " + Number(ri, "%.3f") +
                     " N = " + Number(100 * ratio, "%.1f") + " %";
        c.pass = ratio <= 0.40;
      });
  return checks;
}

namespace {

/// Adds column `y` (minus column `minus` if given) of `run` against t, if the run has data.
bool AddRunSeries(GnuplotPlot::Panel& panel, const StudyRun* run, const std::string& title,
                  const std::string& y, GnuplotPlot::Style style = GnuplotPlot::Style::kLines,
                  const std::string& minus = "") {
  if (run == nullptr || !run->plottable()) return false;
  std::vector<double> values = ColumnOrEmpty(run->result, y);
  if (values.empty()) return false;
  if (!minus.empty()) {
    const std::vector<double> m = ColumnOrEmpty(run->result, minus);
    for (size_t i = 0; i < values.size() && i < m.size(); ++i) values[i] -= m[i];
  }
  panel.AddSeries(title, ColumnOrEmpty(run->result, "t"), std::move(values), style);
  return true;
}

/// |column| with zeros as gaps (log scale).
bool AddAbsSeries(GnuplotPlot::Panel& panel, const StudyRun* run, const std::string& title,
                  const std::string& y) {
  if (run == nullptr || !run->plottable()) return false;
  std::vector<double> values = ColumnOrEmpty(run->result, y);
  for (double& v : values) v = v == 0.0 ? std::nan("") : std::abs(v);
  panel.AddSeries(title, ColumnOrEmpty(run->result, "t"), std::move(values));
  return true;
}

std::string Method(const StudyRun* run) {
  return run ? std::string(diagrams::ToString(run->config.controller)) : "?";
}

/// The intention x_h from whichever run has it.
void AddIntention(GnuplotPlot::Panel& panel, const StudyRun* a, const StudyRun* b) {
  const StudyRun* source = a && a->plottable() ? a : (b && b->plottable() ? b : nullptr);
  if (source) AddRunSeries(panel, source, "x_h (intention)", "xh", GnuplotPlot::Style::kDashed);
}

bool Drawable(const GnuplotPlot& plot) {
  for (int i = 0; i < plot.num_panels(); ++i)
    if (plot.panel(i).series().empty()) return false;
  return true;
}

}  // namespace

std::vector<StudyFigure> WriteStudyFigures(const Study& study, const fs::path& dir) {
  std::vector<StudyFigure> figures;
  // All figures at once (with gnuplot: one process, its start-up costs more than a figure).
  std::deque<GnuplotPlot> plots;
  std::vector<GnuplotPlot::Figure> batch;
  auto write = [&](GnuplotPlot& plot, const std::string& file, const std::string& caption) {
    StudyFigure f{file, caption, false};
    if (Drawable(plot)) {
      plots.push_back(std::move(plot));
      batch.push_back({&plots.back(), dir / file});
      f.written = true;
    }
    figures.push_back(std::move(f));
  };
  using Style = GnuplotPlot::Style;
  const StudyRun* p_imp = study.Find(Scenario::kPointToPoint, Controller::kImpedance);
  const StudyRun* p_ada = study.Find(Scenario::kPointToPoint, Controller::kAdaptive);
  const StudyRun* q_imp = study.Find(Scenario::kPeriodic, Controller::kImpedance);
  const StudyRun* q_lrn = study.Find(Scenario::kPeriodic, Controller::kLearning);
  const StudyRun* a_imp = study.Find(Scenario::kArbitrary, Controller::kImpedance);
  const StudyRun* a_nn = study.Find(Scenario::kArbitrary, Controller::kNn);

  // Positions vs the intention, with the distance to it below.
  auto position = [&](const StudyRun* base, const StudyRun* method, const std::string& file,
                      const std::string& title, const std::string& caption) {
    GnuplotPlot plot(title);
    auto& top =
        plot.panel().SetXLabel("t [s]").SetYLabel("x [m]").SetKey("bottom right opaque box");
    AddRunSeries(top, base, "x, " + Method(base), "x");
    AddRunSeries(top, method, "x, " + Method(method), "x");
    AddIntention(top, base, method);
    auto& bottom = plot.AddPanel().SetXLabel("t [s]").SetYLabel("x − x_h [m]");
    AddRunSeries(bottom, base, Method(base), "x", Style::kLines, "xh");
    AddRunSeries(bottom, method, Method(method), "x", Style::kLines, "xh");
    bottom.AddHorizontalLine(0.0);
    write(plot, file, caption);
  };
  // The interaction force, linear and |f| on a log scale with the 0.1 N threshold.
  auto force = [&](const StudyRun* base, const StudyRun* method, const std::string& file,
                   const std::string& title, const std::string& caption) {
    GnuplotPlot plot(title);
    auto& top = plot.panel().SetXLabel("t [s]").SetYLabel("f [N]");
    AddRunSeries(top, base, Method(base), "f");
    AddRunSeries(top, method, Method(method), "f");
    top.AddHorizontalLine(0.0);
    auto& bottom = plot.AddPanel().SetXLabel("t [s]").SetYLabel("|f| [N]").SetLogY().SetKey(
        "top right opaque box");
    AddAbsSeries(bottom, base, Method(base), "f");
    AddAbsSeries(bottom, method, Method(method), "f");
    bottom.AddHorizontalLine(0.1, "0.1 N");
    write(plot, file, caption);
  };

  position(p_imp, p_ada, "fig04_position_point_to_point.png",
           "Fig. 4: point-to-point, tip position x and intention x_h",
           Printf("Fig. 4 — point-to-point: tip position of impedance and adaptive control "
                  "against the intention x_h = %g m (below: x − x_h).",
                  p_ada ? p_ada->config.target : diagrams::PaperLoopConfig().target));
  force(p_imp, p_ada, "fig05_force_point_to_point.png", "Fig. 5: point-to-point, interaction force",
        "Fig. 5 — point-to-point: interaction force f (below: |f| on a log scale with the 0.1 N "
        "threshold).");
  {
    GnuplotPlot plot("Fig. 6: point-to-point, estimates of the adaptive law (18)");
    auto& top = plot.panel().SetXLabel("t [s]").SetYLabel("x̂_h [m]").SetKey("bottom right");
    AddRunSeries(top, p_ada, "x̂_h", "xh_hat");
    AddRunSeries(top, p_ada, "x_h", "xh", Style::kDashed);
    auto& bottom = plot.AddPanel().SetXLabel("t [s]").SetYLabel("estimate");
    AddRunSeries(bottom, p_ada, "ĉ_h", "ch_hat");
    AddRunSeries(bottom, p_ada, "k̂1", "k1_hat");
    AddRunSeries(bottom, p_ada, "k̂2", "k2_hat");
    bottom.AddHorizontalLine(0.0);
    write(plot, "fig06_estimates_point_to_point.png",
          "Fig. 6 — point-to-point, adaptive law: x̂_h against x_h; ĉ_h, k̂1, k̂2.");
  }
  {
    GnuplotPlot plot("Fig. 7: point-to-point, joint tracking error");
    auto& e1 = plot.panel().SetXLabel("t [s]").SetYLabel("e1 [rad]");
    AddRunSeries(e1, p_imp, Method(p_imp), "e1");
    AddRunSeries(e1, p_ada, Method(p_ada), "e1");
    auto& e2 = plot.AddPanel().SetXLabel("t [s]").SetYLabel("e2 [rad]");
    AddRunSeries(e2, p_imp, Method(p_imp), "e2");
    AddRunSeries(e2, p_ada, Method(p_ada), "e2");
    write(plot, "fig07_joint_error_point_to_point.png",
          "Fig. 7 — point-to-point: joint tracking errors e1, e2 of the inner loop.");
  }
  {
    GnuplotPlot plot("Fig. 8: point-to-point, inner-loop parameter estimates Υ̂");
    auto& top = plot.panel().SetTitle("adaptive").SetXLabel("t [s]").SetYLabel("Υ̂");
    auto& bottom = plot.AddPanel().SetTitle("impedance").SetXLabel("t [s]").SetYLabel("Υ̂");
    for (int i = 1; i <= 3; ++i) {
      const std::string col = "upsilon" + std::to_string(i);
      AddRunSeries(top, p_ada, "Υ̂" + std::to_string(i), col);
      AddRunSeries(bottom, p_imp, "Υ̂" + std::to_string(i), col);
    }
    write(plot, "fig08_inner_parameters_point_to_point.png",
          "Fig. 8 — point-to-point: inner-loop parameter estimates Υ̂ (adaptive above, impedance "
          "below).");
  }
  position(q_imp, q_lrn, "fig09_position_periodic.png",
           "Fig. 9: periodic, tip position x and intention x_h", [&] {
             const diagrams::PaperLoopConfig c =
                 q_lrn ? q_lrn->config : diagrams::PaperLoopConfig();
             return Printf(
                 "Fig. 9 — periodic: tip position of impedance and learning control "
                 "against x_h = %g + %g sin(%g t) (below: x − x_h).",
                 c.mean, c.amplitude, c.omega);
           }());
  force(q_imp, q_lrn, "fig10_force_periodic.png", "Fig. 10: periodic, interaction force",
        "Fig. 10 — periodic: interaction force f.");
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
    if (!panel.series().empty()) {
      panel.SetXRange(0.5, static_cast<double>(panel.series().front().x.size()) + 0.5);
    }
    write(plot, "fig10b_rms_per_period_periodic.png",
          Printf("Learning per iteration — periodic: RMS force over each period T = %g s, both "
                 "methods (log scale).",
                 q_lrn ? q_lrn->config.EffectiveLearningPeriod()
                       : diagrams::PaperLoopConfig().EffectiveLearningPeriod()));
  }
  position(a_imp, a_nn, "fig11_position_arbitrary.png",
           "Fig. 11: arbitrary motion, tip position x and intention x_h",
           "Fig. 11 — arbitrary: tip position of impedance and NN control against x_h (below: "
           "x − x_h).");
  force(a_imp, a_nn, "fig12_force_arbitrary.png", "Fig. 12: arbitrary motion, interaction force",
        "Fig. 12 — arbitrary: interaction force f.");
  // --set applies to every run: the first one's plots.renderer is the study's.
  analysis::WritePlots(batch, study.runs.empty() ? analysis::PlotRenderer::kBuiltin
                                                 : study.runs.front().config.plots_renderer);
  return figures;
}

void WriteStudyReport(const Study& study, const std::vector<BoundCheck>& checks,
                      const std::vector<StudyFigure>& figures, const ReportContext& context,
                      const fs::path& dir) {
  MarkdownReport report;
  report.AddHeading(1, "forcesync: the simulation study of Li & Ge (Section 5.1)");
  std::string command;
  for (const auto& a : context.command_line) command += (command.empty() ? "" : " ") + a;
  report.AddParagraph(
      "Six closed-loop runs of the force-tracking controller: point-to-point (impedance vs "
      "adaptive law (18), 15 s), periodic (impedance vs learning law (20), 20 s) and arbitrary "
      "motion (impedance vs RBF-network law (21), 4 s). Each run's trajectory.csv and "
      "summary.json are in the directory named after it; the command line and the wall times "
      "are at the end.");
  if (!study.omitted.empty()) {
    std::string s = "Runs left out by --cases (their bounds are skipped): ";
    for (size_t i = 0; i < study.omitted.size(); ++i)
      s += (i ? ", " : "") + ("`" + study.omitted[i] + "`");
    report.AddParagraph(s + ".");
  }
  if (context.changed_keys.empty()) {
    report.AddParagraph("All config keys at their defaults (`forcesync keys`).");
  } else {
    std::string s = "Keys changed from the defaults: ";
    for (size_t i = 0; i < context.changed_keys.size(); ++i)
      s += (i ? ", " : "") + ("`" + context.changed_keys[i] + "`");
    report.AddParagraph(s + ".");
  }

  if (!study.warnings.empty()) {
    report.AddHeading(2, "Warnings");
    report.AddBulletList(study.warnings);
  }
  if (!context.plot_error.empty())
    report.AddParagraph("**The figures could not be drawn:** " + context.plot_error +
                        " (`--no-plots` runs without gnuplot).");

  // Verdict.
  int failed = 0, runs_failed = 0, skipped = 0;
  for (const auto& c : checks) {
    failed += c.pass || c.skipped ? 0 : 1;
    skipped += c.skipped ? 1 : 0;
  }
  for (const auto& r : study.runs) runs_failed += r.ok() ? 0 : 1;
  std::string verdict;
  if (runs_failed > 0)
    verdict += "**" + std::to_string(runs_failed) + " of " + std::to_string(study.runs.size()) +
               " runs did not complete** (see the status column). ";
  const int judged = static_cast<int>(checks.size()) - skipped;
  verdict += failed == 0 ? "**All " + std::to_string(judged) + " acceptance bounds hold.**"
                         : "**" + std::to_string(failed) + " of " + std::to_string(judged) +
                               " acceptance bounds FAIL.**";
  if (skipped > 0) verdict += " " + std::to_string(skipped) + " skipped (runs not in --cases).";
  report.AddHeading(2, "Acceptance bounds");
  report.AddParagraph(verdict +
                      " Bounds of docs/equations.md §8 and docs/controller_recipe.md §8, "
                      "evaluated on the runs below.");
  std::vector<std::vector<MarkdownReport::Cell>> rows;
  for (const auto& c : checks)
    rows.push_back(
        {c.name, c.bound, c.measured, c.skipped ? "skipped" : (c.pass ? "pass" : "**FAIL**")});
  report.AddTable({"check", "bound", "measured", "result"}, rows);

  report.AddHeading(2, "Metrics per run");
  report.AddParagraph(
      "f(0), f(end): the force at the first and last sample; RMS and peak over the run; "
      "settling: the time after which |f| < 0.1 N for good (— if it never settles); RMS per "
      "period over windows of T = 4 s (periodic) or the whole run (otherwise); max joint error "
      "max |e1|, |e2|; max |estimate| over x̂_h, ĉ_h, k̂1, k̂2, Υ̂.");
  rows.clear();
  for (const StudyRun& run : study.runs) {
    const std::string label = RunLabel(run.config);
    if (!run.ran) {
      rows.push_back({label, "not run: " + run.error, "—", "—", "—", "—", "—", "—", "—", "—", "—"});
      continue;
    }
    const auto& r = run.result;
    const auto& f = r.force;
    const bool data = r.trajectory && r.trajectory->num_rows() > 0;
    const std::string status = r.status.ok() ? "ok"
                                             : std::string(OutcomeName(r.status.outcome)) + " at " +
                                                   Number(r.status.time, "%g") + " s";
    if (!data) {
      rows.push_back({label, status, "—", "—", "—", "—", "—", "—", "—", "—", "—"});
      continue;
    }
    rows.push_back({label, status, f.initial_value, f.final_value, f.rms, f.peak_abs,
                    f.settles ? Number(f.time_below) : std::string("—"), List(f.rms_per_period),
                    r.max_joint_error, r.max_abs_estimate, r.final_x});
  }
  report.AddTable({"run", "status", "f(0) [N]", "f(end) [N]", "RMS |f| [N]", "peak |f| [N]",
                   "settling (|f| < 0.1 N) [s]", "RMS per period [N]", "max joint error [rad]",
                   "max |estimate|", "final x [m]"},
                  rows);

  // The Lyapunov monitors of every run with an estimator (docs/stability_analysis.md).
  rows.clear();
  for (const StudyRun& run : study.runs) {
    const diagrams::StabilityReport& st = run.result.stability;
    if (!run.ran || !st.checked) continue;
    for (const auto& in : st.inequalities)
      rows.push_back({RunLabel(run.config), in.name,
                      Printf("%ld / %ld", in.violations, in.intervals),
                      in.intervals > 0 ? Number(in.worst_margin, "%.3g") : std::string("—"),
                      Printf("%.3g of %.3g", in.summed_excess, in.required_decrease),
                      in.cumulative_holds() ? std::string("holds") : std::string("broken")});
  }
  if (!rows.empty()) {
    report.AddHeading(2, "Stability statements");
    report.AddParagraph(
        "Each decrease inequality of Theorems 1-3 checked on every controller tick interval, "
        "under the paper's reading of the true k-parameters and the corrected one, plain and in "
        "Lemma 2's form with the measured tracking error (docs/stability_analysis.md): broken "
        "intervals of those checked, the worst margin, the summed excess against the decrease "
        "required, and the integrated statement V(t) - V(0) <= -c int f^2. Per run in its "
        "summary.json (stability.lyapunov).");
    report.AddTable(
        {"run", "statement", "broken / intervals", "worst margin", "summed excess", "integrated"},
        rows);
  }

  report.AddHeading(2, "Run statistics");
  rows.clear();
  for (const StudyRun& run : study.runs) {
    if (!run.ran) continue;
    const auto& s = run.result.stats;
    const double simulated =
        run.result.trajectory && run.result.trajectory->num_rows() > 0
            ? run.result.trajectory->at(run.result.trajectory->num_rows() - 1, 0)
            : run.result.status.time;
    rows.push_back({RunLabel(run.config), simulated, s.steps, s.rhs_evaluations, s.events,
                    s.discrete_updates, s.integrator_restarts});
  }
  report.AddTable({"run", "simulated [s]", "steps", "rhs evaluations", "events", "discrete updates",
                   "integrator restarts"},
                  rows);
  const StudyRun* any = study.runs.empty() ? nullptr : &study.runs.front();
  if (any)
    report.AddParagraph(
        Printf("Arm backend %s, integrator %s, controller period %g s, log period "
               "%g s.",
               std::string(ArmBackendName(any->config.arm.backend)).c_str(),
               std::string(systems::IntegratorKindName(any->config.integrator)).c_str(),
               any->config.controller_period, any->config.log_period));

  auto section = [&](const std::string& heading, const std::vector<std::string>& prefixes) {
    report.AddHeading(2, heading);
    for (const StudyFigure& f : figures) {
      bool match = false;
      for (const auto& p : prefixes) match = match || f.file.rfind(p, 0) == 0;
      if (!match) continue;
      if (f.written) {
        report.AddImage(f.caption, "figures/" + f.file);
        report.AddParagraph(f.caption);
      } else {
        report.AddParagraph(f.caption + " *(not drawn: no data)*");
      }
    }
  };
  section("Point-to-point motion (Figs. 4–8)", {"fig04", "fig05", "fig06", "fig07", "fig08"});
  section("Periodic motion (Figs. 9–10, learning per iteration)", {"fig09", "fig10"});
  section("Arbitrary motion (Figs. 11–12)", {"fig11", "fig12"});

  // The only part that depends on the machine and the command line, kept last.
  report.AddHeading(2, "How this was made");
  report.AddCodeBlock(command.empty() ? "forcesync paper" : command, "sh");
  rows.clear();
  for (const StudyRun& run : study.runs) {
    if (!run.ran) continue;
    const auto& st = run.result.stats;
    const double simulated =
        run.result.trajectory && run.result.trajectory->num_rows() > 0
            ? run.result.trajectory->at(run.result.trajectory->num_rows() - 1, 0)
            : run.result.status.time;
    rows.push_back(
        {RunLabel(run.config), st.wall_time, run.total_wall_time,
         st.wall_time > 0 ? Number(simulated / st.wall_time, "%.3g") : std::string("—")});
  }
  report.AddTable({"run", "simulator wall [s]", "run wall [s]", "real-time factor"}, rows);
  report.AddParagraph(Printf("Total wall time of the runs and files before this report: %.2f s.",
                             context.wall_time));
  report.WriteTo(dir / "report.md");
}

nlohmann::json StudySummaryJson(const Study& study, const std::vector<BoundCheck>& checks,
                                const ReportContext& context) {
  nlohmann::json j;
  j["tool"] = "forcesync";
  j["rig"] = "arm";
  j["command_line"] = context.command_line;
  j["changed_parameters"] = context.changed_keys;
  j["warnings"] = study.warnings;
  j["omitted_runs"] = study.omitted;
  nlohmann::json runs = nlohmann::json::array();
  bool all_completed = true;
  for (const StudyRun& run : study.runs) {
    nlohmann::json r;
    r["name"] = run.name;
    r["directory"] = run.name;
    r["scenario"] = diagrams::ToString(run.config.scenario);
    r["controller"] = diagrams::ToString(run.config.controller);
    r["ran"] = run.ran;
    nlohmann::json instabilities = nlohmann::json::array();
    for (const KnownInstability& k : run.instabilities) instabilities.push_back(k.ToJson());
    r["known_instabilities"] = instabilities;
    if (!run.ran) {
      r["error"] = run.error;
      all_completed = false;
    } else {
      r["status"] = StatusJson(run.result.status);
      r["metrics"] = MetricsJson(run.result);
      r["statistics"] = StatisticsJson(run.result, run.total_wall_time);
      all_completed = all_completed && run.result.status.ok();
    }
    runs.push_back(std::move(r));
  }
  j["runs"] = runs;
  nlohmann::json bounds = nlohmann::json::array();
  bool all_pass = true;
  for (const auto& c : checks) {
    bounds.push_back({{"check", c.name},
                      {"bound", c.bound},
                      {"measured", c.measured},
                      {"pass", c.pass},
                      {"skipped", c.skipped}});
    all_pass = all_pass && (c.pass || c.skipped);
  }
  j["acceptance"] = bounds;
  j["all_runs_completed"] = all_completed;
  j["all_bounds_pass"] = all_pass;
  j["jobs"] = context.jobs;
  j["wall_time"] = context.wall_time;
  return j;
}

std::vector<std::string> PaperStudyRunNames() {
  std::vector<std::string> names;
  for (const auto& [scenario, controller] : kCases) names.push_back(RunName(scenario, controller));
  return names;
}

Study PlanPaperStudy(const ResolvedConfig& base, const StudyOptions& options) {
  // --cases: a scenario selects both of its runs, a run name one.
  std::vector<bool> selected(std::size(kCases), options.cases.empty());
  for (const std::string& c : options.cases) {
    bool known = false;
    for (size_t i = 0; i < std::size(kCases); ++i)
      if (c == diagrams::ToString(kCases[i].first) ||
          c == RunName(kCases[i].first, kCases[i].second)) {
        selected[i] = true;
        known = true;
      }
    if (!known) {
      std::string allowed = "point-to-point, periodic, arbitrary";
      for (const std::string& name : PaperStudyRunNames()) allowed += ", " + name;
      throw UsageError("--cases: '" + c + "' is unknown; allowed: " + allowed);
    }
  }
  Study study;
  study.warnings = base.warnings;
  for (size_t i = 0; i < std::size(kCases); ++i) {
    const auto& [scenario, controller] = kCases[i];
    if (!selected[i]) {
      study.omitted.push_back(RunName(scenario, controller));
      continue;
    }
    StudyRun run;
    run.config = base.config;
    run.config.scenario = scenario;
    run.config.controller = controller;
    // The study watches every Lyapunov statement unless the user said otherwise.
    if (!base.origin.count("monitor.lyapunov")) run.config.stability.monitors.lyapunov = true;
    run.name = RunName(scenario, controller);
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
      diagrams::BuildPaperLoop(run.config);
    } catch (const std::exception& e) {
      throw UsageError(run.name + ": " + e.what());
    }
    study.runs.push_back(std::move(run));
  }
  // A key that no run of the study reads.
  for (const auto& [key, where] : base.origin) {
    bool read = false;
    for (const StudyRun& run : study.runs) read = read || run.config.KeyInEffect(key);
    if (read) continue;
    const std::string warning = where + ": key '" + key +
                                "' is not used by any run of the study (read by: " +
                                [&] {
                                  for (const auto& info : base.config.Keys())
                                    if (info.key == key) return info.used_by;
                                  return std::string("?");
                                }() +
                                ")";
    if (options.strict) throw UsageError(warning + " (--strict makes an unused key an error)");
    study.warnings.push_back(warning);
  }
  return study;
}

namespace {

void RunOne(StudyRun& run, const diagrams::ProgressCallback& progress,
            const std::atomic<bool>* stop) {
  const auto start = std::chrono::steady_clock::now();
  if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
    run.error = "not run: interrupted";
    return;
  }
  try {
    run.result = diagrams::RunPaperCase(run.config, progress, stop);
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

bool RunPaperStudy(Study* study, const StudyCallbacks& callbacks, int jobs,
                   const std::atomic<bool>* stop) {
  const int n = static_cast<int>(study->runs.size());
  std::mutex lock;  // the callbacks, one at a time
  auto run_index = [&](int i, bool with_progress) {
    StudyRun& run = study->runs[i];
    diagrams::ProgressCallback progress;
    {
      std::lock_guard<std::mutex> guard(lock);
      if (callbacks.started) callbacks.started(i, n, run);
      if (with_progress && callbacks.progress) progress = callbacks.progress(i, n, run);
    }
    RunOne(run, progress, stop);
    std::lock_guard<std::mutex> guard(lock);
    if (callbacks.finished) callbacks.finished(i, n, run);
  };
  RunInParallel(n, jobs, run_index);
  bool all_ok = true;
  for (const StudyRun& run : study->runs) all_ok = all_ok && run.ok();
  return all_ok;
}

StudyOutputs WritePaperStudy(const Study& study, OutputDirectory& dir, const ReportContext& context,
                             bool plots) {
  const fs::path& out = dir.path();
  for (const StudyRun& run : study.runs) {
    if (!run.ran) continue;
    const fs::path run_dir = out / run.name;
    fs::create_directories(run_dir);
    nlohmann::json files = nlohmann::json::array();
    if (run.result.trajectory) {
      WriteTrajectoryCsv(run.result, run_dir / "trajectory.csv");
      dir.Wrote(run.name + "/trajectory.csv");
      files.push_back("trajectory.csv");
    }
    files.push_back("summary.json");
    nlohmann::json summary = RunSummaryJson(run.result, run.total_wall_time, context.command_line);
    summary["rig"] = "arm";
    nlohmann::json instabilities = nlohmann::json::array();
    for (const KnownInstability& k : run.instabilities) instabilities.push_back(k.ToJson());
    summary["known_instabilities"] = instabilities;
    summary["files"] = files;
    analysis::JsonSummary::WriteTo(summary, run_dir / "summary.json");
    dir.Wrote(run.name + "/summary.json");
  }
  StudyOutputs outputs;
  ReportContext report_context = context;
  if (plots) {
    const fs::path figures_dir = out / "figures";
    try {
      fs::create_directories(figures_dir);
      outputs.figures = WriteStudyFigures(study, figures_dir);
      for (const StudyFigure& f : outputs.figures)
        if (f.written) dir.Wrote("figures/" + f.file);
    } catch (const std::exception& e) {
      outputs.plot_error = e.what();
      outputs.figures.clear();
      report_context.plot_error = outputs.plot_error;
    }
  }
  outputs.checks = EvaluateBounds(study);
  for (const BoundCheck& c : outputs.checks) outputs.failed_checks += c.pass || c.skipped ? 0 : 1;
  WriteStudyReport(study, outputs.checks, outputs.figures, report_context, out);
  dir.Wrote("report.md");
  dir.Wrote("summary.json");
  outputs.removed = dir.RemoveStale();
  nlohmann::json summary = StudySummaryJson(study, outputs.checks, report_context);
  summary["plots"] = {{"requested", plots},
                      {"written", plots && outputs.plot_error.empty()},
                      {"error", outputs.plot_error}};
  summary["files"] = dir.written();
  summary["removed_stale_files"] = outputs.removed;
  analysis::JsonSummary::WriteTo(summary, out / "summary.json");
  outputs.files = dir.written();
  outputs.summary = std::move(summary);
  return outputs;
}

StudyOutputs WritePaperStudy(const Study& study, const fs::path& out, const ReportContext& context,
                             bool plots) {
  OutputDirectory dir = OutputDirectory::Prepare(out);
  return WritePaperStudy(study, dir, context, plots);
}

}  // namespace forcesync::study
