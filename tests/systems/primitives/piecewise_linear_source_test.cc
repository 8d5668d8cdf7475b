#include "systems/primitives/piecewise_linear_source.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/framework/diagram_builder.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"
#include "tests/systems/primitives/primitives_test_util.h"

namespace forcesync::primitives {
namespace {

using ::testing::HasSubstr;

/// The expected value for times {1, 2, 4} and values {0, 3, −1}.
double Expected(double t) {
  if (t <= 1.0) return 0.0;
  if (t <= 2.0) return 3.0 * (t - 1.0);
  if (t <= 4.0) return 3.0 - 4.0 * (t - 2.0) / 2.0;
  return -1.0;
}

TEST(PiecewiseLinearSourceTest, InterpolatesAndHoldsTheEndValues) {
  systems::DiagramBuilder builder("d");
  auto* pwl = builder.AddSystem<PiecewiseLinearSource<double>>(
      "pwl", std::vector<double>{1.0, 2.0, 4.0}, std::vector<double>{0.0, 3.0, -1.0});
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.125);
  log.AddPort(pwl->get_output(), "y");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(5.0).ok());
  ASSERT_EQ(log.num_rows(), 41);
  for (int r = 0; r < log.num_rows(); ++r)
    EXPECT_NEAR(log.at(r, 1), Expected(log.at(r, 0)), 1e-14) << "t = " << log.at(r, 0);
}

TEST(PiecewiseLinearSourceTest, IsExactAtTheBreakpointsAndHoldsOutside) {
  PiecewiseLinearSource<double> pwl("pwl", {1.0, 2.0, 4.0}, {0.1, 0.3, -0.7});
  EXPECT_EQ(pwl.ValueAt(-100.0), 0.1);
  EXPECT_EQ(pwl.ValueAt(1.0), 0.1);
  EXPECT_EQ(pwl.ValueAt(2.0), 0.3);
  EXPECT_EQ(pwl.ValueAt(4.0), -0.7);
  EXPECT_EQ(pwl.ValueAt(1e9), -0.7);
  EXPECT_DOUBLE_EQ(pwl.ValueAt(1.5), 0.2);
  EXPECT_DOUBLE_EQ(pwl.ValueAt(3.0), -0.2);
}

TEST(PiecewiseLinearSourceTest, VectorValuesAndASinglePoint) {
  PiecewiseLinearSource<Eigen::Vector2d> pwl("pwl", {0.0, 1.0},
                                             {Eigen::Vector2d(0, 10), Eigen::Vector2d(2, 0)});
  EXPECT_TRUE(pwl.ValueAt(0.25).isApprox(Eigen::Vector2d(0.5, 7.5)));
  auto context = pwl.CreateDefaultContext();
  context->SetTime(0.75);
  context->EvalOutputs();
  EXPECT_TRUE(context->GetOutput(pwl.get_output()).isApprox(Eigen::Vector2d(1.5, 2.5)));

  PiecewiseLinearSource<double> one("one", {3.0}, {4.0});
  EXPECT_EQ(one.ValueAt(0.0), 4.0);
  EXPECT_EQ(one.ValueAt(5.0), 4.0);
}

TEST(PiecewiseLinearSourceTest, RefusesUnsortedTimes) {
  std::string e = test::ParameterErrorOf([] {
    PiecewiseLinearSource<double>("profile", {0.0, 2.0, 1.5}, {0, 1, 2});
  });
  EXPECT_THAT(e, HasSubstr("PiecewiseLinearSource 'profile'"));
  EXPECT_THAT(e, HasSubstr("times[2] = 1.5"));
  EXPECT_THAT(e, HasSubstr("strictly increasing"));
  EXPECT_THAT(e, HasSubstr("> times[1] = 2"));
  e = test::ParameterErrorOf([] { PiecewiseLinearSource<double>("profile", {1.0, 1.0}, {0, 1}); });
  EXPECT_THAT(e, HasSubstr("times[1] = 1"));
}

TEST(PiecewiseLinearSourceTest, RefusesMismatchedOrEmptyOrNonFinite) {
  std::string e = test::ParameterErrorOf([] {
    PiecewiseLinearSource<double>("profile", {0.0, 1.0, 2.0}, {0, 1});
  });
  EXPECT_THAT(e, HasSubstr("PiecewiseLinearSource 'profile'"));
  EXPECT_THAT(e, HasSubstr("3 times and 2 values"));
  e = test::ParameterErrorOf([] { PiecewiseLinearSource<double>("profile", {}, {}); });
  EXPECT_THAT(e, HasSubstr("0 times and 0 values"));
  EXPECT_THAT(e, HasSubstr("at least 1"));
  e = test::ParameterErrorOf([] {
    PiecewiseLinearSource<double>("profile", {0.0, NAN}, {0.0, 1.0});
  });
  EXPECT_THAT(e, HasSubstr("times [s][1] = nan"));
  e = test::ParameterErrorOf([] {
    PiecewiseLinearSource<Eigen::Vector2d>("profile", {0.0, 1.0},
                                           {Eigen::Vector2d(0, 0), Eigen::Vector2d(INFINITY, 0)});
  });
  EXPECT_THAT(e, HasSubstr("values[1][0] = inf"));
}

}  // namespace
}  // namespace forcesync::primitives
