#include "study/rig_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <new>
#include <set>

#include "analysis/json_summary.h"
#include "analysis/markdown_report.h"
#include "analysis/write_plots.h"
#include "study/loop_run.h"
#include "study/report_text.h"
#include "study/run_in_parallel.h"
#include "study/run_output.h"
#include "study/simulation_run.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

namespace fs = std::filesystem;
using analysis::MarkdownReport;

const StudyDefinition& DefinitionOf(const RigDefinition& rig) {
  if (const StudyDefinition* d = rig.study()) return *d;
  throw UsageError("paper: the rig '" + std::string(rig.name()) +
                   "' has no study (its registration declares none)");
}

/// The label of each run in the report's tables: "scenario / law", or the run's name where two
/// runs share that label (the wrist's readings of γ).
std::map<const StudyRun*, std::string> Labels(const Study& study) {
  std::map<std::string, int> count;
  for (const StudyRun& r : study.runs) ++count[RunLabel(*r.config)];
  std::map<const StudyRun*, std::string> labels;
  for (const StudyRun& r : study.runs) {
    const std::string label = RunLabel(*r.config);
    labels[&r] = count[label] > 1 ? r.name : label;
  }
  return labels;
}

void RunOne(const RigDefinition& rig, StudyRun& run, const diagrams::ProgressCallback& progress,
            const std::atomic<bool>* stop) {
  const auto start = std::chrono::steady_clock::now();
  if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
    run.error = "not run: interrupted";
    return;
  }
  try {
    LoopRunOptions options;
    options.progress = progress;
    options.stop = stop;
    run.result = RunLoop(rig, *run.config, options);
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

const StudyRun* Study::Find(const std::string& name) const {
  for (const StudyRun& r : runs)
    if (r.name == name) return &r;
  return nullptr;
}

const StudyRun* Study::RunFor(const std::string& name) const {
  if (const StudyRun* r = Find(name)) return r;
  if (std::find(omitted.begin(), omitted.end(), name) == omitted.end()) return nullptr;
  StudyRun& placeholder = placeholders_.emplace_back();
  placeholder.name = name;
  placeholder.error = kNotInCases;
  return &placeholder;
}

std::vector<const StudyRun*> Study::All() const {
  std::vector<const StudyRun*> all;
  for (const StudyRun& r : runs) all.push_back(&r);
  if (all.empty()) all.push_back(nullptr);
  return all;
}

bool AddRunSeries(analysis::GnuplotPlot::Panel& panel, const StudyRun* run,
                  const std::string& title, const std::string& y,
                  analysis::GnuplotPlot::Style style, const std::string& minus, double scale) {
  if (run == nullptr || !run->plottable()) return false;
  std::vector<double> values = run->result.Column(y);
  if (values.empty()) return false;
  if (!minus.empty()) {
    const std::vector<double> m = run->result.Column(minus);
    for (size_t i = 0; i < values.size() && i < m.size(); ++i) values[i] -= m[i];
  }
  if (scale != 1.0)
    for (double& v : values) v *= scale;
  panel.AddSeries(title, run->result.Column("t"), std::move(values), style);
  return true;
}

bool AddAbsSeries(analysis::GnuplotPlot::Panel& panel, const StudyRun* run,
                  const std::string& title, const std::string& y) {
  if (run == nullptr || !run->plottable()) return false;
  std::vector<double> values = run->result.Column(y);
  for (double& v : values) v = v == 0.0 ? std::nan("") : std::abs(v);
  panel.AddSeries(title, run->result.Column("t"), std::move(values));
  return true;
}

StudyFigure MakeStudyFigure(analysis::GnuplotPlot plot, std::string file, std::string caption,
                            std::string section) {
  StudyFigure f{std::move(file), std::move(caption), std::move(section), std::nullopt, false};
  bool drawable = plot.num_panels() > 0;
  for (int i = 0; i < plot.num_panels(); ++i)
    drawable = drawable && !plot.panel(i).series().empty();
  if (drawable) f.plot.emplace(std::move(plot));
  return f;
}

std::vector<std::string> StudyRunNames(const RigDefinition& rig) {
  std::vector<std::string> names;
  const std::unique_ptr<diagrams::RigConfig> base = rig.NewConfig();
  for (const StudyCase& c : DefinitionOf(rig).Cases(*base)) names.push_back(c.name);
  return names;
}

std::vector<std::string> StudyOptions::ParseCases(const std::string& text) {
  std::vector<std::string> names;
  for (size_t begin = 0;;) {
    const size_t comma = text.find(',', begin);
    const std::string name =
        text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    if (name.empty())
      throw UsageError("--cases '" + text +
                       "': an empty case name; give scenario or run names separated by commas, "
                       "e.g. --cases periodic,arbitrary-nn");
    names.push_back(name);
    if (comma == std::string::npos) return names;
    begin = comma + 1;
  }
}

Study PlanStudy(const RigDefinition& rig, const ResolvedConfig& base, const StudyOptions& options) {
  const StudyDefinition& definition = DefinitionOf(rig);
  const std::vector<StudyCase> cases = definition.Cases(*base.config);
  // --cases: a scenario selects all of its runs, a run name one.
  std::vector<bool> selected(cases.size(), options.cases.empty());
  for (const std::string& wanted : options.cases) {
    bool known = false;
    for (size_t i = 0; i < cases.size(); ++i)
      if (wanted == diagrams::ToString(cases[i].scenario) || wanted == cases[i].name) {
        selected[i] = true;
        known = true;
      }
    if (!known) {
      std::string allowed = "point-to-point, periodic, arbitrary";
      for (const StudyCase& c : cases) allowed += ", " + c.name;
      throw UsageError("--cases: '" + wanted + "' is unknown; allowed: " + allowed);
    }
  }
  Study study;
  study.rig = &rig;
  study.definition = &definition;
  study.warnings = base.warnings;
  for (size_t i = 0; i < cases.size(); ++i) {
    const StudyCase& c = cases[i];
    if (!selected[i]) {
      study.omitted.push_back(c.name);
      continue;
    }
    StudyRun& run = study.runs.emplace_back();
    run.spec = c;
    run.name = c.name;
    run.config = base.config->Clone();
    diagrams::RigConfig& config = *run.config;
    config.loop.scenario = c.scenario;
    config.loop.law = c.law;
    for (const auto& [key, value] : c.settings) config.SetValue(key, value);
    // The study watches every Lyapunov statement unless the user said otherwise.
    if (!base.origin.count("monitor.lyapunov")) config.loop.monitors.lyapunov = true;
    try {
      const CheckedRun checked = CheckRun(rig, config, base.origin, options.limits);
      run.budget = checked.budget;
      run.instabilities = checked.instabilities;
    } catch (const UsageError& e) {
      throw UsageError(run.name + ": " + e.what());
    }
    for (const KnownInstability& k : run.instabilities)
      study.warnings.push_back(run.name + ": " + k.message + " (" + k.reference + ")");
  }
  // A key that no run of the study reads.
  for (const auto& [key, where] : base.origin) {
    bool read = false;
    for (const StudyRun& run : study.runs) read = read || run.config->KeyInEffect(key);
    if (read) continue;
    const config::KeyEntry<diagrams::RigConfig>* e = base.config->Keys().Find(key);
    const std::string warning = where + ": key '" + key +
                                "' is not used by any run of the study (read by: " +
                                (e ? e->UsedByText() : std::string("?")) + ")";
    if (options.strict) throw UsageError(warning + " (--strict makes an unused key an error)");
    study.warnings.push_back(warning);
  }
  return study;
}

bool RunStudy(Study* study, const StudyCallbacks& callbacks, int jobs,
              const std::atomic<bool>* stop) {
  const int n = static_cast<int>(study->runs.size());
  std::mutex lock;  // the callbacks, one at a time
  auto run_index = [&](int i, bool with_progress) {
    StudyRun& run = study->runs[static_cast<size_t>(i)];
    diagrams::ProgressCallback progress;
    {
      std::lock_guard<std::mutex> guard(lock);
      if (callbacks.started) callbacks.started(i, n, run);
      if (with_progress && callbacks.progress) progress = callbacks.progress(i, n, run);
    }
    RunOne(*study->rig, run, progress, stop);
    std::lock_guard<std::mutex> guard(lock);
    if (callbacks.finished) callbacks.finished(i, n, run);
  };
  RunInParallel(n, jobs, run_index);
  bool all_ok = true;
  for (const StudyRun& run : study->runs) all_ok = all_ok && run.ok();
  return all_ok;
}

std::vector<BoundCheck> EvaluateBounds(const Study& study) {
  return study.definition->Bounds(study);
}

namespace {

void WriteReport(const Study& study, const std::vector<BoundCheck>& checks,
                 const std::vector<StudyFigure>& figures, const ReportContext& context,
                 const fs::path& dir) {
  const StudyDefinition& definition = *study.definition;
  const std::map<const StudyRun*, std::string> labels = Labels(study);
  MarkdownReport report;
  report.AddHeading(1, definition.title());
  for (const std::string& p : definition.introduction()) report.AddParagraph(p);
  if (!study.omitted.empty()) {
    std::string s = "Runs left out by --cases (their bounds are skipped): ";
    for (size_t i = 0; i < study.omitted.size(); ++i)
      s += (i ? ", " : "") + ("`" + study.omitted[i] + "`");
    report.AddParagraph(s + ".");
  }
  if (context.changed_keys.empty()) {
    report.AddParagraph("All config keys at their defaults (`forcesync keys --rig " +
                        std::string(study.rig->name()) + "`).");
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
                        " (`--no-plots` runs without them).");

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
  report.AddParagraph(verdict);
  std::vector<std::vector<MarkdownReport::Cell>> rows;
  for (const auto& c : checks)
    rows.push_back(
        {c.name, c.bound, c.measured, c.skipped ? "skipped" : (c.pass ? "pass" : "**FAIL**")});
  report.AddTable({"check", "bound", "measured", "result"}, rows);

  // The metrics of every run: the interaction force's, then the rig's own.
  const diagrams::InteractionUnits u = study.runs.empty() ? diagrams::InteractionUnits::Cartesian()
                                                          : study.runs.front().config->units();
  std::vector<RunMetric> rig_columns;
  for (const StudyRun& run : study.runs)
    for (const RunMetric& m : run.result.metrics)
      if (std::none_of(rig_columns.begin(), rig_columns.end(),
                       [&](const RunMetric& c) { return c.key == m.key; }))
        rig_columns.push_back(m);
  report.AddHeading(2, "Metrics per run");
  report.AddParagraph(
      "f(0), f(end): the interaction force at the first and last sample [" + u.force +
      "]; RMS and peak over the run; settling: the time after which |f| stays below "
      "metrics.threshold (— if it never settles); RMS per period over windows of the learning "
      "period (periodic) or the whole run (otherwise); max |estimate| over the estimates.");
  std::vector<std::string> header = {"run",
                                     "gains",
                                     "status",
                                     "f(0)",
                                     "f(end)",
                                     "RMS |f|",
                                     "peak |f|",
                                     "settling [s]",
                                     "RMS per period",
                                     "max |estimate|",
                                     "final x [" + u.position + "]"};
  for (const RunMetric& c : rig_columns)
    header.push_back(c.label + (c.unit.empty() ? "" : " [" + c.unit + "]"));
  rows.clear();
  for (const StudyRun& run : study.runs) {
    const std::string& label = labels.at(&run);
    std::vector<MarkdownReport::Cell> row = {label, run.spec.reading};
    const bool data = run.ran && run.result.trajectory && run.result.trajectory->num_rows() > 0;
    if (!run.ran) {
      row.push_back("not run: " + run.error);
    } else {
      const auto& s = run.result.status;
      row.push_back(s.ok() ? std::string("ok")
                           : std::string(OutcomeName(s.outcome)) + " at " +
                                 ReportNumber(s.time, "%g") + " s");
    }
    if (!data) {
      while (row.size() < header.size()) row.push_back("—");
      rows.push_back(row);
      continue;
    }
    const RunResult& r = run.result;
    const auto& f = r.force;
    row.insert(row.end(), {f.initial_value, f.final_value, f.rms, f.peak_abs,
                           f.settles ? ReportNumber(f.time_below) : std::string("—"),
                           ReportList(f.rms_per_period), r.max_abs_estimate, r.final_position});
    for (const RunMetric& c : rig_columns) row.push_back(r.Metric(c.key));
    rows.push_back(row);
  }
  report.AddTable(header, rows);

  // The Lyapunov monitors of every run with an estimator (docs/stability_analysis.md).
  rows.clear();
  for (const StudyRun& run : study.runs) {
    const diagrams::StabilityReport& st = run.result.stability;
    if (!run.ran || !st.checked) continue;
    for (const auto& in : st.inequalities)
      rows.push_back({labels.at(&run), in.name, Printf("%ld / %ld", in.violations, in.intervals),
                      in.intervals > 0 ? ReportNumber(in.worst_margin, "%.3g") : std::string("—"),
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
    rows.push_back({labels.at(&run), simulated, s.steps, s.rhs_evaluations, s.events,
                    s.discrete_updates, s.integrator_restarts});
  }
  report.AddTable({"run", "simulated [s]", "steps", "rhs evaluations", "events", "discrete updates",
                   "integrator restarts"},
                  rows);
  if (!study.runs.empty()) {
    const diagrams::LoopSettings& l = study.runs.front().config->loop;
    report.AddParagraph(Printf("Integrator %s, controller period %g s, log period %g s.",
                               std::string(systems::IntegratorKindName(l.integrator)).c_str(),
                               l.controller_period, l.log_period));
  }

  for (const std::string& section : definition.FigureSections()) {
    report.AddHeading(2, section);
    for (const StudyFigure& f : figures) {
      if (f.section != section) continue;
      if (f.written) {
        report.AddImage(f.caption, "figures/" + f.file);
        report.AddParagraph(f.caption);
      } else {
        report.AddParagraph(f.caption + " *(not drawn: " +
                            (!context.plot_error.empty() ? std::string("the renderer failed")
                             : f.plot                    ? std::string("figures off")
                                                         : std::string("no data")) +
                            ")*");
      }
    }
  }

  // The only part that depends on the machine and the command line, kept last.
  std::string command;
  for (const auto& a : context.command_line) command += (command.empty() ? "" : " ") + a;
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
        {labels.at(&run), st.wall_time, run.total_wall_time,
         st.wall_time > 0 ? ReportNumber(simulated / st.wall_time, "%.3g") : std::string("—")});
  }
  report.AddTable({"run", "simulator wall [s]", "run wall [s]", "real-time factor"}, rows);
  report.AddParagraph(Printf("Total wall time of the runs and files before this report: %.2f s.",
                             context.wall_time));
  report.WriteTo(dir / "report.md");
}

nlohmann::json SummaryJson(const Study& study, const std::vector<BoundCheck>& checks,
                           const ReportContext& context) {
  nlohmann::json j;
  j["tool"] = "forcesync";
  j["rig"] = std::string(study.rig->name());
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
    r["scenario"] = diagrams::ToString(run.spec.scenario);
    r["controller"] = run.spec.law;
    r["reading"] = run.spec.reading;
    r["ran"] = run.ran;
    nlohmann::json instabilities = nlohmann::json::array();
    for (const KnownInstability& k : run.instabilities) instabilities.push_back(k.ToJson());
    r["known_instabilities"] = instabilities;
    if (!run.ran) {
      r["error"] = run.error;
      all_completed = false;
    } else {
      r["status"] = StatusJson(run.result.status);
      r["metrics"] = MetricsJson(*study.rig, run.result);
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

}  // namespace

StudyOutputs WriteStudy(const Study& study, OutputDirectory& dir, const ReportContext& context,
                        bool plots) {
  const fs::path& out = dir.path();
  for (const StudyRun& run : study.runs) {
    if (!run.ran) continue;
    const fs::path run_dir = out / run.name;
    fs::create_directories(run_dir);
    nlohmann::json files = nlohmann::json::array();
    if (run.result.trajectory) {
      WriteLoggerCsv(*run.result.trajectory, run_dir / "trajectory.csv");
      dir.Wrote(run.name + "/trajectory.csv");
      files.push_back("trajectory.csv");
    }
    files.push_back("summary.json");
    nlohmann::json summary =
        RunSummaryJson(*study.rig, run.result, run.total_wall_time, context.command_line);
    summary["reading"] = run.spec.reading;
    nlohmann::json instabilities = nlohmann::json::array();
    for (const KnownInstability& k : run.instabilities) instabilities.push_back(k.ToJson());
    summary["known_instabilities"] = instabilities;
    summary["files"] = files;
    analysis::JsonSummary::WriteTo(summary, run_dir / "summary.json");
    dir.Wrote(run.name + "/summary.json");
  }
  StudyOutputs outputs;
  ReportContext report_context = context;
  outputs.figures = study.definition->Figures(study);
  if (plots) {
    std::vector<analysis::GnuplotPlot::Figure> batch;
    for (StudyFigure& f : outputs.figures)
      if (f.plot) batch.push_back({&*f.plot, out / "figures" / f.file});
    try {
      if (!batch.empty()) {
        fs::create_directories(out / "figures");
        // --set applies to every run: the first one's plots.renderer is the study's.
        analysis::WritePlots(batch, study.runs.empty()
                                        ? analysis::PlotRenderer::kBuiltin
                                        : study.runs.front().config->loop.plots_renderer);
      }
      for (StudyFigure& f : outputs.figures)
        if (f.plot) {
          f.written = true;
          dir.Wrote("figures/" + f.file);
        }
    } catch (const std::exception& e) {
      outputs.plot_error = e.what();
      report_context.plot_error = outputs.plot_error;
    }
  }
  outputs.checks = EvaluateBounds(study);
  for (const BoundCheck& c : outputs.checks) outputs.failed_checks += c.pass || c.skipped ? 0 : 1;
  WriteReport(study, outputs.checks, outputs.figures, report_context, out);
  dir.Wrote("report.md");
  dir.Wrote("summary.json");
  outputs.removed = dir.RemoveStale();
  nlohmann::json summary = SummaryJson(study, outputs.checks, report_context);
  summary["plots"] = {{"requested", plots},
                      {"written", plots && outputs.plot_error.empty()},
                      {"error", outputs.plot_error}};
  summary["files"] = dir.written();
  summary["removed_stale_files"] = outputs.removed;
  analysis::JsonSummary::WriteTo(summary, out / "summary.json");
  for (StudyFigure& f : outputs.figures) f.plot.reset();
  outputs.files = dir.written();
  outputs.summary = std::move(summary);
  return outputs;
}

StudyOutputs WriteStudy(const Study& study, const fs::path& out, const ReportContext& context,
                        bool plots) {
  OutputDirectory dir = OutputDirectory::Prepare(out);
  return WriteStudy(study, dir, context, plots);
}

}  // namespace forcesync::study
