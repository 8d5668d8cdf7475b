// The stability map and the measured boundary of an axis, from tables whose verdicts the test
// chooses (no runs): the most severe verdict of a cell wins, a missing run leaves its cell empty,
// and the boundary is where the stable values of an axis end.

#include "study/stability_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "study/sweep_row.h"

namespace forcesync::study {
namespace {

using ::testing::HasSubstr;

SweepRow RowWith(const SweepPlan& plan, long index, Verdict v) {
  SweepRow row = MakeFailedRow(plan, index, "set by the test");
  row.fields[VerdictColumn(plan)] = std::string(VerdictName(v));
  return row;
}

// The cells of DataText: colour of the cell at (x, y), as gnuplot gets it.
long ColourAt(const std::string& data, const std::string& x, const std::string& y) {
  const size_t at = data.find("\n" + x + " " + y + " ");
  if (at == std::string::npos) return -1;
  const size_t end = data.find('\n', at + 1);
  const size_t space = data.rfind(' ', end);
  return std::stol(data.substr(space + 1, end - space - 1));
}

constexpr long kGreen = 0x1a9850, kYellow = 0xfee08b, kRed = 0xd73027, kGrey = 0x7f7f7f;

TEST(StabilityMapTest, EachCellShowsItsMostSevereRunAndAMissingRunLeavesItEmpty) {
  // 2 × 2 grid, 2 Monte Carlo samples per point: runs 2p and 2p + 1 share cell p.
  const SweepPlan plan = SweepPlan::Make(ParseSweepSpec(
      "grid:\n  human.k_h: [20, 50]\n  shaper.omega: [20, 30]\n"
      "monte_carlo: {runs: 2, seed: 1, parameters: {human.c_h: {uniform: [0.5, 5]}}}\n",
      "m.yaml"));
  ASSERT_EQ(plan.size(), 8);
  // Points in file order: (k_h 20, ω 20), (20, 30), (50, 20), (50, 30).
  std::vector<SweepRow> rows = {
      RowWith(plan, 0, Verdict::kConverged), RowWith(plan, 1, Verdict::kConverged),
      RowWith(plan, 2, Verdict::kConverged), RowWith(plan, 3, Verdict::kBounded),
      RowWith(plan, 4, Verdict::kDiverged),  RowWith(plan, 5, Verdict::kConverged),
      RowWith(plan, 6, Verdict::kFailed)};  // run 7 missing: (50, 30) still has run 6
  const SweepTable table(plan, rows);
  const std::string data = MakeStabilityMap(table).DataText();
  // x = human.k_h (first grid axis), y = shaper.omega.
  EXPECT_EQ(ColourAt(data, "20", "20"), kGreen) << data;
  EXPECT_EQ(ColourAt(data, "20", "30"), kYellow) << data;
  EXPECT_EQ(ColourAt(data, "50", "20"), kRed) << data;
  EXPECT_EQ(ColourAt(data, "50", "30"), kGrey) << data;
  // The boundary: between the stable column k_h = 20 and the unstable k_h = 50, two unit edges.
  const std::string boundary = data.substr(data.find("# boundary"));
  EXPECT_EQ(std::count(boundary.begin(), boundary.end(), '\n'), 3) << boundary;

  const SweepTable sparse(plan, {RowWith(plan, 0, Verdict::kConverged)});
  const std::string one = MakeStabilityMap(sparse).DataText();
  EXPECT_EQ(ColourAt(one, "20", "20"), kGreen);
  EXPECT_EQ(ColourAt(one, "50", "20"), -1) << one;  // no run: no cell (white)
}

TEST(StabilityMapTest, TheBoundaryOfAnAxisIsItsFirstChangeOfStabilityEitherWay) {
  const SweepPlan log_plan = SweepPlan::Make(
      ParseSweepSpec("grid:\n  adaptive.gamma: {log: [0.01, 10], count: 4}\n"
                     "map: {x: adaptive.gamma, stable: [converged, bounded, lyapunov_broken]}\n",
                     "b.yaml"));
  auto measure = [&](std::vector<Verdict> v) {
    std::vector<SweepRow> rows;
    for (size_t i = 0; i < v.size(); ++i)
      rows.push_back(RowWith(log_plan, static_cast<long>(i), v[i]));
    return MeasureAxisBoundary(SweepTable(log_plan, rows), "adaptive.gamma");
  };
  using V = Verdict;
  // Stable (with the map's own stable set, lyapunov_broken included) up to 0.1, unstable at 1:
  // the geometric midpoint on a log axis.
  const AxisBoundary b = measure({V::kConverged, V::kLyapunovBroken, V::kDiverged, V::kDiverged});
  ASSERT_TRUE(b.estimate);
  EXPECT_EQ(*b.last_stable, 0.1);
  EXPECT_EQ(*b.first_unstable, 1.0);
  EXPECT_NEAR(*b.estimate, std::sqrt(0.1), 1e-15);
  // The first unstable value ends the stable range even if a larger value is stable again.
  const AxisBoundary gap = measure({V::kConverged, V::kFailed, V::kConverged, V::kConverged});
  EXPECT_EQ(*gap.last_stable, 0.01);
  EXPECT_EQ(*gap.first_unstable, 0.1);
  EXPECT_TRUE(b.stable_below);
  // Unstable below and stable above (a damping): the same pair, the other way round.
  const AxisBoundary above = measure({V::kDiverged, V::kConverged, V::kConverged, V::kConverged});
  ASSERT_TRUE(above.estimate);
  EXPECT_EQ(*above.first_unstable, 0.01);
  EXPECT_EQ(*above.last_stable, 0.1);
  EXPECT_FALSE(above.stable_below);
  // No boundary: stable throughout (or unstable throughout).
  EXPECT_FALSE(measure({V::kDiverged, V::kDiverged, V::kFailed, V::kDiverged}).estimate);
  const AxisBoundary all = measure({V::kConverged, V::kBounded, V::kConverged, V::kConverged});
  EXPECT_FALSE(all.estimate);
  EXPECT_FALSE(all.last_stable);

  // A linear axis takes the arithmetic midpoint; without a map, converged and bounded are stable.
  const SweepPlan lin = SweepPlan::Make(
      ParseSweepSpec("monte_carlo: {runs: 1, parameters: {human.c_h: {uniform: [0.5, 5]}}}\n"
                     "grid:\n  inner.K2: [70, 74, 76]\n",
                     "l.yaml"));
  const SweepTable t(lin, {RowWith(lin, 0, V::kBounded), RowWith(lin, 1, V::kBounded),
                           RowWith(lin, 2, V::kLyapunovBroken)});
  EXPECT_EQ(*MeasureAxisBoundary(t, "inner.K2").estimate, 75.0);
  EXPECT_THROW(MeasureAxisBoundary(t, "human.c_h"), std::invalid_argument);
}

TEST(StabilityMapTest, AMonteCarloOnlySweepHasNoMap) {
  const SweepPlan plan = SweepPlan::Make(ParseSweepSpec(
      "monte_carlo: {runs: 2, parameters: {human.k_h: {uniform: [20, 200]}}}\n", "mc.yaml"));
  try {
    MakeStabilityMap(SweepTable(plan, {}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("the sweep has no map"));
  }
}

}  // namespace
}  // namespace forcesync::study
