#include "analysis/json_summary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/test_directory.h"

namespace forcesync::analysis {
namespace {

namespace fs = std::filesystem;

TEST(JsonSummaryTest, ForceMetricsWithNonFiniteAsNull) {
  MetricsOptions options;
  options.period = 1.0;
  const ForceMetrics m = ComputeForceMetrics({0, 1, 2}, {1.0, 0.5, 0.2}, options);
  const nlohmann::json j = JsonSummary::ToJson(m);
  EXPECT_FALSE(j["settles"].get<bool>());
  EXPECT_TRUE(j["time_below"].is_null());
  EXPECT_DOUBLE_EQ(j["peak_abs"].get<double>(), 1.0);
  EXPECT_EQ(j["rms_per_period"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["threshold"].get<double>(), 0.1);
}

TEST(JsonSummaryTest, MonitorsAndFile) {
  L2NormMonitor l2("s", [](const systems::Context&) { return 1.0; });
  LyapunovMonitor lyap([](const systems::Context&) { return 0.0; },
                       [](const systems::Context&) { return 0.0; });
  const nlohmann::json a = JsonSummary::ToJson(l2);
  EXPECT_EQ(a["name"], "s");
  EXPECT_TRUE(a["bound"].is_null());  // no bound: +inf
  EXPECT_FALSE(a["exceeded"].get<bool>());
  const nlohmann::json b = JsonSummary::ToJson(lyap, true);
  EXPECT_TRUE(b["ok"].get<bool>());
  EXPECT_TRUE(b["t"].is_array());

  const forcesync::test::TestDirectory scratch("forcesync-json-test");
  const fs::path path = scratch.path() / "summary.json";
  JsonSummary::WriteTo({{"l2", a}, {"lyapunov", b}}, path);
  std::ifstream in(path);
  const nlohmann::json back = nlohmann::json::parse(in);
  EXPECT_EQ(back["l2"]["name"], "s");
  EXPECT_THROW(JsonSummary::WriteTo(a, "/nonexistent-dir/x.json"), std::runtime_error);
}

}  // namespace
}  // namespace forcesync::analysis
