#include "study/run_plots.h"

#include <cmath>

#include "analysis/write_plots.h"
#include "config/value_text.h"
#include "study/rig_definition.h"
#include "study/stability_json.h"

namespace forcesync::study {

using analysis::GnuplotPlot;

RunPlots::RunPlots(const RunResult& result, std::string title, std::filesystem::path dir)
    : result_(result),
      title_(std::move(title)),
      dir_(std::move(dir)),
      drawable_(result.plottable()) {}

std::vector<double> RunPlots::Column(const std::string& name, double scale) const {
  std::vector<double> v = result_.Column(name);
  if (scale != 1.0)
    for (double& x : v) x *= scale;
  return v;
}

void RunPlots::Add(GnuplotPlot plot, const std::string& file) {
  if (!drawable_) return;
  plots_.push_back(std::move(plot));
  figures_.push_back({&plots_.back(), dir_ / file});
  files_.push_back(file);
}

void RunPlots::AddPosition(const TrajectoryRoles& roles, const std::string& file,
                           const std::string& label, const std::string& unit, double scale) {
  if (!drawable_) return;
  GnuplotPlot plot(title_ + ": " + label + " and intention");
  auto& panel = plot.panel()
                    .SetXLabel("t [s]")
                    .SetYLabel(roles.position + " [" + unit + "]")
                    .SetKey("bottom right")
                    .AddSeries(roles.position, t(), Column(roles.position, scale));
  if (result_.HasColumn(roles.intention))
    panel.AddSeries(roles.intention + " (intention)", t(), Column(roles.intention, scale),
                    GnuplotPlot::Style::kDashed);
  panel.AddSeries("x0 (rest position)", t(), Column("x0", scale))
      .AddSeries("x_d (command)", t(), Column(roles.command, scale));
  Add(std::move(plot), file);
}

void RunPlots::AddForce(const TrajectoryRoles& roles, const std::string& file,
                        const std::string& symbol, const std::string& unit) {
  if (!drawable_) return;
  GnuplotPlot plot(title_ + ": interaction " + (unit == "N" ? "force" : "torque"));
  plot.panel()
      .SetXLabel("t [s]")
      .SetYLabel(symbol + " [" + unit + "]")
      .AddSeries(symbol, t(), Column(roles.force));
  std::vector<double> magnitude = Column(roles.force);
  for (double& v : magnitude) v = v == 0.0 ? std::nan("") : std::abs(v);
  const double threshold = result_.config->loop.metrics_threshold;
  plot.AddPanel()
      .SetXLabel("t [s]")
      .SetYLabel("|" + symbol + "| [" + unit + "]")
      .SetLogY()
      .AddSeries("|" + symbol + "|", t(), magnitude)
      .AddHorizontalLine(threshold, config::FormatShort(threshold) + " " + unit);
  Add(std::move(plot), file);
}

void RunPlots::AddEstimates(const TrajectoryRoles& roles, const std::string& unit, double scale) {
  if (!drawable_ || !result_.HasColumn("xh_hat")) return;
  GnuplotPlot plot(title_ + ": intention estimates");
  auto& top = plot.panel()
                  .SetXLabel("t [s]")
                  .SetYLabel("x̂_h [" + unit + "]")
                  .SetKey("bottom right")
                  .AddSeries("x̂_h", t(), Column("xh_hat", scale));
  if (result_.HasColumn(roles.intention))
    top.AddSeries("x_h", t(), Column(roles.intention, scale), GnuplotPlot::Style::kDashed);
  plot.AddPanel()
      .SetXLabel("t [s]")
      .SetYLabel("estimate")
      .AddSeries("ĉ_h", t(), Column("ch_hat"))
      .AddSeries("k̂1", t(), Column("k1_hat"))
      .AddSeries("k̂2", t(), Column("k2_hat"));
  Add(std::move(plot), "estimates.png");
}

void RunPlots::AddStability() {
  if (!drawable_) return;
  for (auto& [plot, name] : StabilityPlots(result_.stability, title_)) Add(std::move(plot), name);
}

std::vector<std::string> RunPlots::Write() {
  if (figures_.empty()) return {};
  analysis::WritePlots(figures_, result_.config->loop.plots_renderer);
  return files_;
}

}  // namespace forcesync::study
