#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "analysis/gnuplot_plot.h"
#include "diagrams/stability_report.h"

namespace forcesync::study {

/// The Lyapunov monitors' findings as JSON (summary.json → stability.lyapunov; docs/cli.md and
/// docs/stability_analysis.md name the fields); non-finite numbers are null.
nlohmann::json StabilityJson(const diagrams::StabilityReport& report);

/// Adds `stability.lyapunov` to a run's summary `j` when the monitors ran.
void AddStabilityJson(const diagrams::StabilityReport& report, nlohmann::json* j);

/// The findings in a few lines of text for a command's output (`hardware --monitor lyapunov`):
/// the theorem, each inequality's broken intervals and integrated form, the L2 budgets, Lemma 2's
/// error, f → 0, the states, each with its basis ([model] or [measured] on the robot), and the
/// basis note. Empty when the monitors did not run.
std::vector<std::string> StabilityLines(const diagrams::StabilityReport& report);

/// The plot of each V(t) against its bounds (one panel per reading: V, V(t_0) − c∫f² and
/// V(t_0) + ∫(−c f² + e f)), with its file name ("lyapunov.png"); empty when nothing was recorded.
std::vector<std::pair<analysis::GnuplotPlot, std::string>> StabilityPlots(
    const diagrams::StabilityReport& report, const std::string& title);

}  // namespace forcesync::study
