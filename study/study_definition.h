#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/gnuplot_plot.h"
#include "diagrams/rig_config.h"
#include "diagrams/scenario.h"
#include "study/bound_check.h"

namespace forcesync::study {

struct Study;

/// One run of a study: a scenario with a law, keys set over the study's base config (a reading of
/// the paper's gains), and what that reading is.
struct StudyCase {
  std::string name;  ///< "point-to-point-adaptive", the directory of its files
  diagrams::Scenario scenario = diagrams::Scenario::kPointToPoint;
  std::string law;  ///< run.controller
  /// Keys set after the base config's (key, value), in order.
  std::vector<std::pair<std::string, std::string>> settings;
  std::string reading = "paper";  ///< "paper", or what differs and why

  /// The case "<scenario>-<law><suffix>".
  static StudyCase Of(diagrams::Scenario scenario, std::string law, std::string suffix = "",
                      std::vector<std::pair<std::string, std::string>> settings = {},
                      std::string reading = "paper") {
    StudyCase c;
    c.name = std::string(diagrams::ToString(scenario)) + "-" + law + suffix;
    c.scenario = scenario;
    c.law = std::move(law);
    c.settings = std::move(settings);
    c.reading = std::move(reading);
    return c;
  }
};

/// A figure of a study's report: its file under DIR/figures/, its caption, the section of the
/// report it belongs to, and its plot (none when a run it needs has no data: "not drawn").
struct StudyFigure {
  std::string file;
  std::string caption;
  std::string section;
  std::optional<analysis::GnuplotPlot> plot;
  bool written = false;
};

/// The study a rig reproduces (`forcesync paper --rig NAME`): its runs, the paper's claims as
/// acceptance bounds over them, the figures, and the words of its report. The generic study
/// (study/rig_study.h) plans, runs and writes it: every run in DIR/<name>/, the figures in
/// DIR/figures/, DIR/report.md and DIR/summary.json.
class StudyDefinition {
 public:
  virtual ~StudyDefinition() = default;
  /// The report's title ("forcesync: the paper's study (Li & Ge, Section 5.1)").
  virtual std::string title() const = 0;
  /// The report's paragraphs before its tables: what runs, and how to read them.
  virtual std::vector<std::string> introduction() const = 0;
  /// The runs over `base` in their fixed order (their gains may follow the base: γ = 2/C_d).
  virtual std::vector<StudyCase> Cases(const diagrams::RigConfig& base) const = 0;
  /// The acceptance bounds (Study::RunFor gives a run by name, a placeholder for one --cases left
  /// out so that its bounds are skipped, not failed).
  virtual std::vector<BoundCheck> Bounds(const Study& study) const = 0;
  /// The figures, in the report's order; a figure whose runs have no data has no plot.
  virtual std::vector<StudyFigure> Figures(const Study& study) const = 0;
  /// The report's figure sections, in order.
  virtual std::vector<std::string> FigureSections() const = 0;
};

}  // namespace forcesync::study
