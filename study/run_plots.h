#pragma once

#include <deque>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/gnuplot_plot.h"
#include "analysis/plot_renderer.h"
#include "study/run_result.h"

namespace forcesync::study {

struct TrajectoryRoles;

/// The PNG figures of one run, drawn together (with gnuplot: one process; its start-up costs more
/// than a figure): the standard figures every rig has — the position against the intention and
/// the command, the interaction force, the estimates, V(t) against its bounds — and whatever a
/// rig adds (Add). Write() draws them all and returns their file names.
class RunPlots {
 public:
  /// For `result` (fewer than two rows: nothing is drawn), titled `title`, into `dir`.
  RunPlots(const RunResult& result, std::string title, std::filesystem::path dir);

  /// x (its column `roles.position`), x_h, x0 and x_d against t in `unit` (values × scale).
  void AddPosition(const TrajectoryRoles& roles, const std::string& file, const std::string& label,
                   const std::string& unit, double scale = 1.0);
  /// f, and |f| on a log scale with the metrics' threshold.
  void AddForce(const TrajectoryRoles& roles, const std::string& file, const std::string& symbol,
                const std::string& unit);
  /// x̂_h against x_h (× scale, in `unit`), and ĉ_h, k̂1, k̂2 (with a law's estimates only).
  void AddEstimates(const TrajectoryRoles& roles, const std::string& unit, double scale = 1.0);
  /// V(t) against its bounds (monitor.lyapunov).
  void AddStability();
  /// A rig's own figure.
  void Add(analysis::GnuplotPlot plot, const std::string& file);

  const RunResult& result() const { return result_; }
  const std::string& title() const { return title_; }
  bool drawable() const { return drawable_; }
  /// t and a column (empty if the run has no such column).
  std::vector<double> t() const { return result_.Column("t"); }
  std::vector<double> Column(const std::string& name, double scale = 1.0) const;

  /// Draws every figure added (with the config's plots.renderer) and returns their names.
  /// Throws std::runtime_error if a file cannot be written or the renderer fails.
  std::vector<std::string> Write();

 private:
  const RunResult& result_;
  std::string title_;
  std::filesystem::path dir_;
  bool drawable_;
  std::deque<analysis::GnuplotPlot> plots_;
  std::vector<analysis::GnuplotPlot::Figure> figures_;
  std::vector<std::string> files_;
};

}  // namespace forcesync::study
