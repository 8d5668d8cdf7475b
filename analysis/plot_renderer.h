#pragma once

#include <string_view>

namespace forcesync::analysis {

/// What draws the PNG figures of a run (config key plots.renderer): PngFigureRenderer in this
/// process (kBuiltin, the default: no process is started, a figure costs milliseconds), or gnuplot
/// (kGnuplot: GnuplotPlot::WritePngs, one gnuplot process for all figures; its pngcairo output as
/// before). Both draw the same description and the same decimated points. analysis::WritePlots
/// (analysis/write_plots.h) draws with the chosen one.
enum class PlotRenderer { kBuiltin, kGnuplot };

/// "builtin" | "gnuplot".
std::string_view PlotRendererName(PlotRenderer renderer);
/// The inverse of PlotRendererName; std::invalid_argument naming `key` and the allowed values.
PlotRenderer ParsePlotRenderer(std::string_view key, std::string_view text);

}  // namespace forcesync::analysis
