#include "analysis/write_plots.h"

#include "analysis/png_figure_renderer.h"

namespace forcesync::analysis {

void WritePlots(const std::vector<GnuplotPlot::Figure>& figures, PlotRenderer renderer) {
  if (figures.empty()) return;
  if (renderer == PlotRenderer::kGnuplot) {
    GnuplotPlot::WritePngs(figures);
    return;
  }
  PngFigureRenderer().WritePngs(figures);
}

}  // namespace forcesync::analysis
