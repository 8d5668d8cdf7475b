#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "analysis/gnuplot_heat_map.h"
#include "study/sweep_table.h"

namespace forcesync::study {

/// The stability map of a sweep: a heat map over the map's grid axes (SweepSpec::map), each cell
/// coloured by the most severe verdict of the runs at that point (several runs share a cell when
/// the sweep has Monte Carlo samples or more grid axes than the map shows), and the measured
/// boundary — the edges between cells of a `stable` verdict and the others. Colours: converged
/// green, bounded yellow, lyapunov_broken orange, diverged red, failed grey; white = no run yet.
/// A log-range axis is drawn logarithmic. Throws std::invalid_argument if the plan has no map.
analysis::GnuplotHeatMap MakeStabilityMap(const SweepTable& table);

/// MakeStabilityMap(table).WritePng(png).
void WriteStabilityMap(const SweepTable& table, const std::filesystem::path& png);

/// Where the stability of a numeric grid axis first changes, scanning its values upwards with the
/// other axes at any value (a point is stable when every run there has a stable verdict; the
/// map's `stable` set, converged and bounded by default): the stable and the unstable value on
/// either side, whichever side is stable (a gain is stable below its boundary, a damping above);
/// all unset when the axis does not change.
struct AxisBoundary {
  /// The two neighbouring values (of those that ran) across the first change of stability along
  /// the axis: the stable one and the unstable one, whichever is higher.
  std::optional<double> last_stable;
  std::optional<double> first_unstable;
  bool stable_below = true;  ///< the stable side is below the boundary (a gain); false: above
  /// The boundary estimate: the midpoint (geometric on a log axis) of the two.
  std::optional<double> estimate;
};
AxisBoundary MeasureAxisBoundary(const SweepTable& table, const std::string& key);

}  // namespace forcesync::study
