#include "study/stability_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace forcesync::study {
namespace {

int AxisIndex(const SweepPlan& plan, const std::string& key) {
  for (size_t a = 0; a < plan.spec().grid.size(); ++a)
    if (plan.spec().grid[a].key == key) return static_cast<int>(a);
  throw std::invalid_argument("stability map: '" + key + "' is not a grid axis");
}

std::vector<double> Centres(const SweepAxis& axis) {
  if (axis.numeric) return axis.numbers;
  std::vector<double> c;  // a text axis (controller names): evenly spaced positions
  for (size_t i = 0; i < axis.values.size(); ++i) c.push_back(static_cast<double>(i));
  return c;
}

bool Stable(const StabilityMapSpec& map, Verdict v) {
  return std::find(map.stable.begin(), map.stable.end(), v) != map.stable.end();
}

}  // namespace

analysis::GnuplotHeatMap MakeStabilityMap(const SweepTable& table) {
  const SweepPlan& plan = table.plan();
  if (!plan.spec().map) throw std::invalid_argument("stability map: the sweep has no map");
  const StabilityMapSpec& map = *plan.spec().map;
  const int ax = AxisIndex(plan, map.x_key);
  const int ay = map.y_key.empty() ? -1 : AxisIndex(plan, map.y_key);
  const SweepAxis& x = plan.spec().grid[ax];
  analysis::GnuplotHeatMap out(plan.spec().name.empty() ? "stability map: " + map.x_key +
                                                              (ay >= 0 ? " x " + map.y_key : "")
                                                        : plan.spec().name);
  out.SetXAxis(map.x_key + (x.numeric ? "" : " (0, 1, ... = the listed values)"), Centres(x),
               x.log_spaced);
  if (ay >= 0) {
    const SweepAxis& y = plan.spec().grid[ay];
    out.SetYAxis(map.y_key, Centres(y), y.log_spaced);
  } else {
    out.SetYAxis("(one axis)", {0.0});
  }
  out.SetCategories({{"converged", "#1a9850"},
                     {"bounded", "#fee08b"},
                     {"lyapunov_broken", "#fc8d59"},
                     {"diverged", "#d73027"},
                     {"failed", "#7f7f7f"}});
  const size_t nx = x.values.size();
  const size_t ny = ay >= 0 ? plan.spec().grid[ay].values.size() : 1;
  std::vector<int> worst(nx * ny, -1);
  for (const SweepRow& row : table.rows()) {
    const std::vector<long> c = plan.GridCoordinates(row.index);
    const size_t cell = static_cast<size_t>(ay >= 0 ? c[ay] : 0) * nx + static_cast<size_t>(c[ax]);
    worst[cell] = std::max(worst[cell], static_cast<int>(table.VerdictOf(row)));
  }
  for (size_t iy = 0; iy < ny; ++iy)
    for (size_t ix = 0; ix < nx; ++ix)
      out.SetCell(static_cast<int>(ix), static_cast<int>(iy), worst[iy * nx + ix]);
  std::vector<bool> stable;
  for (int v = 0; v < 5; ++v) stable.push_back(Stable(map, static_cast<Verdict>(v)));
  out.SetStableCategories(stable);
  return out;
}

void WriteStabilityMap(const SweepTable& table, const std::filesystem::path& png) {
  MakeStabilityMap(table).WritePng(png);
}

AxisBoundary MeasureAxisBoundary(const SweepTable& table, const std::string& key) {
  const SweepPlan& plan = table.plan();
  const int a = AxisIndex(plan, key);
  const SweepAxis& axis = plan.spec().grid[a];
  if (!axis.numeric)
    throw std::invalid_argument("MeasureAxisBoundary: '" + key + "' is not numeric");
  const std::vector<Verdict> stable_verdicts =
      plan.spec().map ? plan.spec().map->stable
                      : std::vector<Verdict>{Verdict::kConverged, Verdict::kBounded};
  std::vector<int> state(axis.values.size(), 0);  // 0 no run, 1 stable, 2 unstable
  for (const SweepRow& row : table.rows()) {
    const long i = plan.GridCoordinates(row.index)[a];
    const Verdict v = table.VerdictOf(row);
    const bool ok =
        std::find(stable_verdicts.begin(), stable_verdicts.end(), v) != stable_verdicts.end();
    state[i] = std::max(state[i], ok ? 1 : 2);
  }
  // The first change of stability between neighbouring values that ran, whichever side is the
  // stable one (a gain stable below its boundary, a damping stable above it).
  AxisBoundary b;
  long previous = -1;
  for (size_t i = 0; i < state.size(); ++i) {
    if (state[i] == 0) continue;
    if (previous >= 0 && state[i] != state[static_cast<size_t>(previous)]) {
      const double here = axis.numbers[i], before = axis.numbers[static_cast<size_t>(previous)];
      b.last_stable = state[i] == 1 ? here : before;
      b.first_unstable = state[i] == 1 ? before : here;
      b.stable_below = state[i] == 2;
      b.estimate = axis.log_spaced ? std::sqrt(here * before) : 0.5 * (here + before);
      break;
    }
    previous = static_cast<long>(i);
  }
  return b;
}

}  // namespace forcesync::study
