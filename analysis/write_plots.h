#pragma once

#include <vector>

#include "analysis/gnuplot_plot.h"
#include "analysis/plot_renderer.h"

namespace forcesync::analysis {

/// Writes every figure with `renderer`, each atomically; on failure none is committed (the
/// errors of PngFigureRenderer::WritePngs or GnuplotPlot::WritePngs). Apart from
/// plot_renderer.h so that the config tables, which name the renderer, do not link the renderers.
void WritePlots(const std::vector<GnuplotPlot::Figure>& figures, PlotRenderer renderer);

}  // namespace forcesync::analysis
