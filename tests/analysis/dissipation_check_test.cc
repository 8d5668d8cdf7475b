#include "analysis/dissipation_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "tests/support/counting_allocator.h"

namespace forcesync::analysis {
namespace {

// V = e^{−2t}, w = −2V: V̇ = w exactly; sampled at dt with S_k = ∫ w dt = V(t_{k+1}) − V(t_k).
TEST(DissipationCheckTest, AnExactStorageHoldsOnEveryIntervalAndIntegrated) {
  DissipationCheck check;
  const double dt = 1e-3;
  check.Start(0.0, 1.0);
  for (int k = 1; k <= 1000; ++k) {
    const double v = std::exp(-2.0 * k * dt), v_prev = std::exp(-2.0 * (k - 1) * dt);
    EXPECT_TRUE(check.Add(k * dt, v, v - v_prev, std::abs(v - v_prev)));
  }
  EXPECT_TRUE(check.ok());
  EXPECT_EQ(check.intervals(), 1000);
  EXPECT_EQ(check.summed_excess(), 0.0);
  EXPECT_NEAR(check.required_decrease(), 1.0 - std::exp(-2.0), 1e-12);
  EXPECT_GE(check.worst_cumulative_margin(), 0.0);
}

// A V at rest (no supply) recomputed each sample moves by its round-off: tens of ulps are not a
// violation (the wrist's V1 at rest, 0.021875 → 0.021875 − 4.9e-16), a change of 1e-12 is.
TEST(DissipationCheckTest, RoundOffOfAVAtRestIsNotAViolation) {
  DissipationCheck check;
  const double v = 0.021875;
  check.Start(0.0, v);
  EXPECT_TRUE(check.Add(1e-3, v + 100 * std::numeric_limits<double>::epsilon() * v, 0.0, 0.0));
  EXPECT_TRUE(check.Add(2e-3, v, 0.0, 0.0));
  EXPECT_TRUE(check.ok());
  EXPECT_FALSE(check.Add(3e-3, v + 1e-12, 0.0, 0.0));
}

TEST(DissipationCheckTest, ABrokenIntervalIsRecordedWithItsMarginTimeAndValues) {
  DissipationCheck::Options o;
  o.name = "V1";
  o.relative_tolerance = 0.0;
  DissipationCheck check(o);
  check.Start(0.0, 1.0);
  EXPECT_TRUE(check.Add(1.0, 0.5, -0.5, 0.5));   // ΔV = −0.5 ≤ −0.5
  EXPECT_FALSE(check.Add(2.0, 0.4, -0.3, 0.3));  // ΔV = −0.1 > −0.3: margin −0.2
  EXPECT_TRUE(check.Add(3.0, 0.0, -0.1, 0.1));   // ΔV = −0.4 ≤ −0.1
  EXPECT_EQ(check.violations(), 1);
  EXPECT_NEAR(check.worst().margin, -0.2, 1e-12);
  EXPECT_EQ(check.worst().t_begin, 1.0);
  EXPECT_EQ(check.worst().t_end, 2.0);
  EXPECT_EQ(check.worst().v_begin, 0.5);
  EXPECT_EQ(check.worst().v_end, 0.4);
  EXPECT_EQ(check.first_violation().t_begin, 1.0);
  EXPECT_NEAR(check.summed_excess(), 0.2, 1e-12);
  EXPECT_NEAR(check.required_decrease(), 0.9, 1e-12);
  // Integrated: V(3) − V(0) = −1 ≤ ΣS = −0.9 holds at the end; after interval 2 it did not
  // (V(2) − V(0) = −0.6 against ΣS = −0.8: margin −0.2).
  EXPECT_NEAR(check.cumulative_margin(), 0.1, 1e-12);
  EXPECT_NEAR(check.worst_cumulative_margin(), -0.2, 1e-12);
  EXPECT_NE(check.Summary().find("V1"), std::string::npos);
}

TEST(DissipationCheckTest, IntervalsBeforeTheStartTimeOnlyMoveTheStart) {
  DissipationCheck::Options o;
  o.start_time = 1.0;
  DissipationCheck check(o);
  check.Start(0.0, 1.0);
  EXPECT_TRUE(check.Add(1.0, 5.0, -1.0, 1.0));  // begins at 0 < 1: not checked
  EXPECT_EQ(check.intervals(), 0);
  EXPECT_TRUE(check.Add(2.0, 4.0, -1.0, 1.0));
  EXPECT_EQ(check.intervals(), 1);
  EXPECT_EQ(check.initial_time(), 1.0);
  EXPECT_EQ(check.initial_value(), 5.0);
}

TEST(DissipationCheckTest, NonFiniteValuesAreViolationsAndAddAllocatesNothing) {
  DissipationCheck check;
  check.Start(0.0, 1.0);
  {
    test::AllocationCounter counter;
    for (int k = 1; k <= 100000; ++k) check.Add(k * 1e-3, 1.0, 0.0, 0.0);  // the record decimates
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_LE(check.recorded_times().size(), 4096u);
  EXPECT_FALSE(check.Add(101.0, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  EXPECT_EQ(check.worst().margin, -std::numeric_limits<double>::infinity());
  DissipationCheck::Options bad;
  bad.decimation = 0;
  EXPECT_THROW(DissipationCheck{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace forcesync::analysis
