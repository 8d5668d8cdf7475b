#include "analysis/force_metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace forcesync::analysis {
namespace {

using ::testing::HasSubstr;

std::vector<double> Linspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = a + (b - a) * i / (n - 1);
  return v;
}

template <typename F>
std::vector<double> Map(const std::vector<double>& t, F f) {
  std::vector<double> v;
  for (double x : t) v.push_back(f(x));
  return v;
}

// Checks that `fn` throws std::invalid_argument whose message contains `text`.
template <typename Fn>
void ExpectInvalid(Fn fn, const std::string& text) {
  try {
    fn();
    ADD_FAILURE() << "no exception; expected one containing '" << text << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(text));
  }
}

TEST(ForceMetricsTest, ExponentialDecayMatchesClosedForm) {
  // f = −2.5 e^{−t} on [0, 5]: ∫ f² = 6.25 (1 − e^{−10}) / 2.
  const auto t = Linspace(0.0, 5.0, 50001);
  const auto f = Map(t, [](double x) { return -2.5 * std::exp(-x); });
  const ForceMetrics m = ComputeForceMetrics(t, f);
  const double integral = 6.25 * (1 - std::exp(-10.0)) / 2;
  EXPECT_NEAR(m.l2_norm, std::sqrt(integral), 1e-7);
  EXPECT_NEAR(m.rms, std::sqrt(integral / 5.0), 1e-7);
  EXPECT_DOUBLE_EQ(m.peak_abs, 2.5);
  EXPECT_DOUBLE_EQ(m.initial_value, -2.5);
  EXPECT_DOUBLE_EQ(m.final_value, f.back());
  EXPECT_DOUBLE_EQ(m.final_abs, -f.back());
  EXPECT_DOUBLE_EQ(m.duration, 5.0);
  // |f| = 0.1 at t = ln 25.
  EXPECT_TRUE(m.settles);
  EXPECT_NEAR(m.time_below, std::log(25.0), 1e-8);
  EXPECT_TRUE(m.rms_per_period.empty());
}

TEST(ForceMetricsTest, TimeBelowIsTheLastEntryIntoTheBand) {
  // Enters the band, leaves it at t = 3 (|f| = 0.5), then decays into it for good at t = 4.5.
  const std::vector<double> t = {0, 1, 2, 3, 4, 5, 6};
  const std::vector<double> f = {1.0, 0.05, 0.02, -0.5, 0.3, -0.01, 0.0};
  MetricsOptions no_interp;
  no_interp.interpolate_time_below = false;
  EXPECT_DOUBLE_EQ(ComputeForceMetrics(t, f, no_interp).time_below, 5.0);
  // Interpolated between |f(4)| = 0.3 and |f(5)| = 0.01: 4 + 0.2/0.29.
  EXPECT_NEAR(ComputeForceMetrics(t, f).time_below, 4.0 + 0.2 / 0.29, 1e-12);
  // Threshold 0.6: only the first sample is above.
  MetricsOptions wide;
  wide.threshold = 0.6;
  EXPECT_NEAR(ComputeForceMetrics(t, f, wide).time_below, 0.4 / 0.95, 1e-12);
}

TEST(ForceMetricsTest, NeverSettlingGivesInfinityNotNan) {
  const std::vector<double> t = {0, 1, 2};
  const ForceMetrics m = ComputeForceMetrics(t, {0.05, 0.01, 0.2});
  EXPECT_FALSE(m.settles);
  EXPECT_TRUE(std::isinf(m.time_below));
  EXPECT_GT(m.time_below, 0);
  // Always below: settled from the start.
  const ForceMetrics quiet = ComputeForceMetrics(t, {0.05, -0.01, 0.02});
  EXPECT_TRUE(quiet.settles);
  EXPECT_DOUBLE_EQ(quiet.time_below, 0.0);
}

TEST(ForceMetricsTest, RmsPerPeriodOfShrinkingSine) {
  // f = a_k sin(2π t / T) in period k, amplitude a_k = 3.5 / 2^k; RMS of a full sine = a/√2.
  const double period = 4.0;
  const auto t = Linspace(0.0, 20.0, 20001);
  const auto f = Map(t, [&](double x) {
    const int k = std::min(4, static_cast<int>(x / period));
    return 3.5 / std::pow(2.0, k) * std::sin(2 * M_PI * x / period);
  });
  MetricsOptions options;
  options.period = period;
  const ForceMetrics m = ComputeForceMetrics(t, f, options);
  ASSERT_EQ(m.rms_per_period.size(), 5u);  // the last window ends exactly at t = 20 and counts
  for (int k = 0; k < 5; ++k)
    EXPECT_NEAR(m.rms_per_period[k], 3.5 / std::pow(2.0, k) / std::sqrt(2.0), 1e-5) << k;
  // The windows' ∫ f² add up to the whole run's.
  double sum = 0;
  for (double r : m.rms_per_period) sum += r * r * period;
  EXPECT_NEAR(sum, m.l2_norm * m.l2_norm, 1e-9);
}

TEST(ForceMetricsTest, PartialLastPeriodIsExcludedAndWindowEndsAreInterpolated) {
  // Samples every 0.3 s do not land on the window ends (1, 2, 3); f = 2 is constant.
  const auto t = Linspace(0.0, 3.6, 13);
  const std::vector<double> f(t.size(), 2.0);
  MetricsOptions options;
  options.period = 1.0;
  ForceMetrics m = ComputeForceMetrics(t, f, options);
  ASSERT_EQ(m.rms_per_period.size(), 3u);  // [3, 4] is incomplete
  for (double r : m.rms_per_period) EXPECT_NEAR(r, 2.0, 1e-12);
  options.period_start = 0.5;
  m = ComputeForceMetrics(t, f, options);
  EXPECT_EQ(m.rms_per_period.size(), 3u);  // [0.5,1.5], [1.5,2.5], [2.5,3.5]
  options.period_start = 10.0;
  ExpectInvalid([&] { ComputeForceMetrics(t, f, options); }, "period_start");
}

TEST(ForceMetricsTest, SingleSample) {
  const ForceMetrics m = ComputeForceMetrics({1.0}, {-0.3});
  EXPECT_DOUBLE_EQ(m.rms, 0.3);
  EXPECT_DOUBLE_EQ(m.l2_norm, 0.0);
  EXPECT_FALSE(m.settles);
}

TEST(ForceMetricsTest, RefusesBadInput) {
  ExpectInvalid([] { ComputeForceMetrics({}, {}); }, "empty");
  ExpectInvalid([] { ComputeForceMetrics({0, 1, 2}, {1, 2}); }, "t has 3 samples but f has 2");
  ExpectInvalid(
      [] {
        ComputeForceMetrics({0, 1, 1}, {1, 2, 3});
      },
      "not strictly increasing: t[2] = 1 after t[1] = 1");
  ExpectInvalid([] { ComputeForceMetrics({0, 2, 1}, {1, 2, 3}); }, "t[2] = 1");
  ExpectInvalid(
      [] {
        ComputeForceMetrics({0, 1}, {1, std::numeric_limits<double>::quiet_NaN()});
      },
      "f[1] = nan is not finite (at t = 1 s)");
  MetricsOptions bad;
  bad.threshold = 0;
  ExpectInvalid([&] { ComputeForceMetrics({0, 1}, {1, 1}, bad); }, "threshold");
  bad = {};
  bad.period = -4;
  ExpectInvalid([&] { ComputeForceMetrics({0, 1}, {1, 1}, bad); }, "period = -4");
}

TEST(ForceMetricsTest, Helpers) {
  EXPECT_DOUBLE_EQ(MaxAbs({0.001, -0.003, 0.002}), 0.003);
  EXPECT_DOUBLE_EQ(MaxAbsDifference({1.0, 2.0}, {1.5, 1.0}), 1.0);
  EXPECT_DOUBLE_EQ(MaxAbsAfter({0, 1, 2, 3}, {5, -4, 0.1, -0.2}, 1.5), 0.2);
  EXPECT_DOUBLE_EQ(TrapezoidIntegral({0, 1, 3}, {0, 2, 2}), 1.0 + 4.0);
  EXPECT_NEAR(Rms({0, 1, 2}, {3, 3, 3}), 3.0, 1e-15);
  ExpectInvalid([] { MaxAbs({}); }, "MaxAbs: empty");
  ExpectInvalid([] { MaxAbsDifference({1}, {1, 2}); }, "a has 1 samples but b has 2");
  ExpectInvalid([] { MaxAbsAfter({0, 1}, {1, 1}, 2.0); }, "no sample at or after");
  ExpectInvalid([] { TrapezoidIntegral({0, 1}, {1}); }, "TrapezoidIntegral");
}

}  // namespace
}  // namespace forcesync::analysis
