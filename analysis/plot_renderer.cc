#include "analysis/plot_renderer.h"

#include <stdexcept>
#include <string>

namespace forcesync::analysis {

std::string_view PlotRendererName(PlotRenderer renderer) {
  return renderer == PlotRenderer::kGnuplot ? "gnuplot" : "builtin";
}

PlotRenderer ParsePlotRenderer(std::string_view key, std::string_view text) {
  if (text == "builtin") return PlotRenderer::kBuiltin;
  if (text == "gnuplot") return PlotRenderer::kGnuplot;
  throw std::invalid_argument(std::string(key) + ": '" + std::string(text) +
                              "' is unknown; allowed: builtin, gnuplot");
}

}  // namespace forcesync::analysis
