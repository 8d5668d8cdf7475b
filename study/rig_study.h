#pragma once

#include <atomic>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diagrams/progress_callback.h"
#include "study/bound_check.h"
#include "study/config_loader.h"
#include "study/known_instabilities.h"
#include "study/output_directory.h"
#include "study/rig_definition.h"
#include "study/run_budget.h"
#include "study/run_result.h"
#include "study/study_definition.h"

namespace forcesync::study {

/// One run of a study and where its files go (DIR/<name>/).
struct StudyRun {
  StudyCase spec;
  std::string name;  ///< spec.name
  std::unique_ptr<diagrams::RigConfig> config;
  RunResult result;
  bool ran = false;              ///< the run returned (false if it threw or never started)
  std::string error;             ///< what it threw, or why it did not start ("interrupted")
  double total_wall_time = 0.0;  ///< [s] build + simulate + metrics
  RunBudget budget;              ///< its cost, checked when planned
  std::vector<KnownInstability> instabilities;  ///< the documented regions it is in

  /// Ran and reached the end.
  bool ok() const { return ran && result.status.ok(); }
  /// Has at least two logged rows (can be plotted).
  bool plottable() const { return ran && result.plottable(); }
};

/// The runs of a rig's study (its StudyDefinition) in their fixed order.
struct Study {
  const RigDefinition* rig = nullptr;
  const StudyDefinition* definition = nullptr;
  std::deque<StudyRun> runs;
  /// The runs --cases left out (their bounds are skipped, not failed).
  std::vector<std::string> omitted;
  /// One line each, printed before the runs and kept in summary.json and the report: deprecated
  /// key spellings, keys no run reads, known instabilities ("<run>: known instability: …").
  std::vector<std::string> warnings;

  /// The run called `name`, or nullptr.
  const StudyRun* Find(const std::string& name) const;
  /// The run called `name`; for a run --cases left out, a placeholder whose error is kNotInCases
  /// (JudgeOverRuns skips its bounds); nullptr for a name the study does not have.
  const StudyRun* RunFor(const std::string& name) const;
  /// Every run, for the bounds that judge them all (a null entry when there is none).
  std::vector<const StudyRun*> All() const;

 private:
  mutable std::deque<StudyRun> placeholders_;
};

/// How a study is planned besides its config.
struct StudyOptions {
  /// --cases: scenario names (each with all of its runs) or run names ("periodic-learning");
  /// empty = all. An unknown name is a UsageError listing the allowed ones.
  std::vector<std::string> cases;
  ResourceLimits limits;  ///< per run (--max-rows, --max-steps)
  /// --cases as given ("periodic,arbitrary-nn") split at its commas; UsageError for an empty
  /// name (--cases "", --cases ",", "a,,b", a comma at an end).
  static std::vector<std::string> ParseCases(const std::string& text);
  bool strict = false;  ///< a key that no run reads is an error, not a warning
};

/// The runs of `rig`'s study over `base` (scenario, law and the case's keys set per run; those
/// `options` selects), each checked (CheckRun: validated, its cost, built once), so that a bad
/// value is a UsageError (naming the run and where the value was set) before anything runs; the
/// warnings (base.warnings, unused keys, known instabilities) are collected in Study::warnings.
/// The Lyapunov monitors are on in every run (monitor.lyapunov) unless the user set that key.
/// UsageError if the rig has no study.
Study PlanStudy(const RigDefinition& rig, const ResolvedConfig& base,
                const StudyOptions& options = {});

/// What RunStudy reports while it runs.
struct StudyCallbacks {
  /// Before run `index` (0-based) of `count`.
  std::function<void(int index, int count, const StudyRun& run)> started;
  /// The simulated-time progress callback of run `index` (may return an empty function).
  std::function<diagrams::ProgressCallback(int index, int count, const StudyRun& run)> progress;
  /// After run `index`: run.ran, run.error, run.result say how it went.
  std::function<void(int index, int count, const StudyRun& run)> finished;
};

/// Runs every planned run, `jobs` at a time (≥ 1; each thread builds and runs its own diagram, so
/// the results do not depend on `jobs`). A run that throws or stops early is recorded in its
/// StudyRun (a result, never an exception of this function). Once `stop` is set the running runs
/// stop at their next tick (kInterrupted) and the others do not start (error "not run:
/// interrupted"). The callbacks are called one at a time (under a lock); `progress` only when
/// jobs == 1. Returns true if every run reached its end.
bool RunStudy(Study* study, const StudyCallbacks& callbacks = {}, int jobs = 1,
              const std::atomic<bool>* stop = nullptr);

/// The rig's acceptance bounds over the study's runs.
std::vector<BoundCheck> EvaluateBounds(const Study& study);

/// Everything the report says besides the runs.
struct ReportContext {
  std::vector<std::string> command_line;
  std::vector<std::string> changed_keys;  ///< "key=value" that differ from the defaults
  double wall_time = 0.0;                 ///< [s] of the whole `paper` command so far
  int jobs = 1;                           ///< runs in parallel (summary.json only)
  std::string plot_error;                 ///< why the figures were not drawn ("" = drawn or off)
};

/// The files of a study, written by WriteStudy.
struct StudyOutputs {
  std::vector<BoundCheck> checks;
  std::vector<StudyFigure> figures;  ///< (their plots dropped once drawn)
  int failed_checks = 0;             ///< failed bounds (skipped ones are not failures)
  std::string plot_error;            ///< why the figures were not drawn ("" = drawn, or plots off)
  std::vector<std::string> files;    ///< every file written, relative to the directory
  std::vector<std::string> removed;  ///< stale files of a previous run removed
  nlohmann::json summary;            ///< DIR/summary.json
};

/// Writes DIR/<run>/{trajectory.csv,summary.json} for every run that ran, DIR/figures/*.png
/// (unless `plots` is false), DIR/report.md and DIR/summary.json, every file atomically, then
/// removes the previous run's stale files (OutputDirectory::RemoveStale) and commits summary.json
/// last. The report and summary.json are written whatever happens to the figures (a renderer that
/// fails: plot_error, recorded in both). Everything in the report above its last section ("How
/// this was made") depends only on the runs, so it is the same whatever --jobs. Throws
/// std::runtime_error naming the file when another file cannot be written.
StudyOutputs WriteStudy(const Study& study, OutputDirectory& dir, const ReportContext& context,
                        bool plots = true);
/// The same into a directory prepared here (OutputDirectory::Prepare).
StudyOutputs WriteStudy(const Study& study, const std::filesystem::path& dir,
                        const ReportContext& context, bool plots = true);

/// Helpers of the studies' figures: column `y` of `run` against t (minus column `minus` if given,
/// times `scale`), if the run has data; returns whether a series was added.
bool AddRunSeries(analysis::GnuplotPlot::Panel& panel, const StudyRun* run,
                  const std::string& title, const std::string& y,
                  analysis::GnuplotPlot::Style style = analysis::GnuplotPlot::Style::kLines,
                  const std::string& minus = "", double scale = 1.0);
/// |column| with zeros as gaps (a log scale).
bool AddAbsSeries(analysis::GnuplotPlot::Panel& panel, const StudyRun* run,
                  const std::string& title, const std::string& y);
/// A figure for the study: its plot if every panel has a series (else none: "not drawn").
StudyFigure MakeStudyFigure(analysis::GnuplotPlot plot, std::string file, std::string caption,
                            std::string section);

/// The run names of `rig`'s study at its defaults, in order.
std::vector<std::string> StudyRunNames(const RigDefinition& rig);

}  // namespace forcesync::study
