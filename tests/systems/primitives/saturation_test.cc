#include "systems/primitives/saturation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/sine_source.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"
#include "tests/systems/primitives/primitives_test_util.h"

namespace forcesync::primitives {
namespace {

using ::testing::HasSubstr;
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(SaturationTest, ClipsEachComponentToItsLimits) {
  systems::DiagramBuilder builder("d");
  auto* sine = builder.AddSystem<SineSource<Eigen::Vector3d>>("sine", 2.0, 3.0);
  auto* sat = builder.AddSystem<Saturation<Eigen::Vector3d>>(
      "sat", Eigen::Vector3d(-1.0, -kInf, 0.5), Eigen::Vector3d(0.5, 1.0, 0.5));
  builder.Connect(sine->get_output(), sat->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.01);
  log.AddPort(sine->get_output(), "u");
  log.AddPort(sat->get_output(), "y");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(3.0).ok());
  ASSERT_EQ(log.num_rows(), 301);
  int clipped_low = 0, clipped_high = 0;
  for (int r = 0; r < log.num_rows(); ++r) {
    const double u = 2.0 * std::sin(3.0 * log.at(r, 0));
    ASSERT_DOUBLE_EQ(log.at(r, 1), u);
    EXPECT_EQ(log.at(r, 4), std::clamp(u, -1.0, 0.5));
    EXPECT_EQ(log.at(r, 5), std::min(u, 1.0));  // one-sided: lower = −inf
    EXPECT_EQ(log.at(r, 6), 0.5);               // lower = upper: constant
    clipped_low += u < -1.0;
    clipped_high += u > 0.5;
  }
  EXPECT_GT(clipped_low, 10);
  EXPECT_GT(clipped_high, 10);
}

TEST(SaturationTest, ScalarAndCommonLimits) {
  Saturation<double> sat("sat", -2.0, 3.0);
  auto context = sat.CreateDefaultContext();
  for (double u : {-5.0, -2.0, 0.7, 3.0, 9.0}) {
    context->FixInputPort(sat.get_input(), u);
    context->EvalOutputs();
    EXPECT_EQ(context->GetOutput(sat.get_output()), std::clamp(u, -2.0, 3.0));
  }
  Saturation<Eigen::Vector2d> common("common", -1.0, 1.0);
  EXPECT_EQ(common.lower(), Eigen::Vector2d(-1, -1));
  EXPECT_EQ(common.upper(), Eigen::Vector2d(1, 1));
}

TEST(SaturationTest, RefusesLowerAboveUpper) {
  std::string e = test::ParameterErrorOf([] {
    Saturation<Eigen::Vector2d>("torque_limit", Eigen::Vector2d(-1, 3), Eigen::Vector2d(1, 2));
  });
  EXPECT_THAT(e, HasSubstr("Saturation 'torque_limit'"));
  EXPECT_THAT(e, HasSubstr("lower[1] = 3 > upper[1] = 2"));
  EXPECT_THAT(e, HasSubstr("lower <= upper"));
  e = test::ParameterErrorOf([] { Saturation<double>("limit", 1.0, -1.0); });
  EXPECT_THAT(e, HasSubstr("lower = 1 > upper = -1"));
}

TEST(SaturationTest, RefusesNanAndInfiniteLimitsOnTheWrongSide) {
  std::string e = test::ParameterErrorOf([] { Saturation<double>("limit", NAN, 1.0); });
  EXPECT_THAT(e, HasSubstr("Saturation 'limit': lower = nan"));
  e = test::ParameterErrorOf([] { Saturation<double>("limit", 0.0, NAN); });
  EXPECT_THAT(e, HasSubstr("upper = nan"));
  e = test::ParameterErrorOf([] { Saturation<double>("limit", kInf, kInf); });
  EXPECT_THAT(e, HasSubstr("lower = inf"));
  e = test::ParameterErrorOf([] { Saturation<double>("limit", -kInf, -kInf); });
  EXPECT_THAT(e, HasSubstr("upper = -inf"));
}

}  // namespace
}  // namespace forcesync::primitives
