#include "systems/primitives/sine_source.h"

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

TEST(SineSourceTest, MatchesTheClosedFormPerComponent) {
  const Eigen::Vector2d amplitude(2.0, 0.5), omega(3.0, 10.0), phase(0.25, -1.0), offset(1.0, -4.0);
  systems::DiagramBuilder builder("d");
  auto* sine =
      builder.AddSystem<SineSource<Eigen::Vector2d>>("sine", amplitude, omega, phase, offset);
  auto* scalar = builder.AddSystem<SineSource<double>>("scalar", 1.5, 2.0);
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.01);
  log.AddPort(sine->get_output(), "y");
  log.AddPort(scalar->get_output(), "s");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(2.0).ok());
  ASSERT_EQ(log.num_rows(), 201);
  for (int r = 0; r < log.num_rows(); ++r) {
    const double t = log.at(r, 0);
    for (int i = 0; i < 2; ++i)
      EXPECT_DOUBLE_EQ(log.at(r, 1 + i),
                       offset[i] + amplitude[i] * std::sin(omega[i] * t + phase[i]));
    EXPECT_DOUBLE_EQ(log.at(r, 3), 1.5 * std::sin(2.0 * t));
  }
}

TEST(SineSourceTest, ScalarParametersApplyToEveryComponent) {
  SineSource<Eigen::Vector3d> sine("sine", 2.0, 1.0, 0.5, 3.0);
  auto context = sine.CreateDefaultContext();
  context->SetTime(0.7);
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(sine.get_output()),
            Eigen::Vector3d::Constant(3.0 + 2.0 * std::sin(0.7 + 0.5)));
}

// The source caches y at the last t (RK4 asks twice at its midpoint): going back to an earlier t,
// and two contexts of one block evaluated in turn, must still give y(t) of each.
TEST(SineSourceTest, TheCachedValueIsThatOfTheContextsTime) {
  SineSource<double> sine("sine", 2.0, 3.0, 0.1, -1.0);
  auto a = sine.CreateDefaultContext();
  auto b = sine.CreateDefaultContext();
  const auto y = [&](systems::Context& c, double t) {
    c.SetTime(t);
    c.EvalOutputs();
    return c.GetOutput(sine.get_output());
  };
  const auto exact = [](double t) { return -1.0 + 2.0 * std::sin(3.0 * t + 0.1); };
  EXPECT_EQ(y(*a, 0.0), exact(0.0));  // t = 0 at the first evaluation: computed, not the zeros
  EXPECT_EQ(y(*a, 0.3), exact(0.3));
  EXPECT_EQ(y(*b, 0.7), exact(0.7));
  EXPECT_EQ(y(*a, 0.3), exact(0.3));
  EXPECT_EQ(y(*a, 0.1), exact(0.1));
  EXPECT_EQ(y(*b, 0.7), exact(0.7));
  const std::unique_ptr<systems::Context> copy = a->Clone();
  EXPECT_EQ(y(*copy, 0.1), exact(0.1));
  EXPECT_EQ(y(*copy, 0.2), exact(0.2));
}

TEST(SineSourceTest, RefusesBadParameters) {
  std::string e = test::ParameterErrorOf([] {
    SineSource<Eigen::Vector2d>("ref", Eigen::Vector2d(1, 1), Eigen::Vector2d(1, -2),
                                Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0));
  });
  EXPECT_THAT(e, HasSubstr("SineSource 'ref'"));
  EXPECT_THAT(e, HasSubstr("omega [rad/s][1] = -2"));
  EXPECT_THAT(e, HasSubstr(">= 0"));
  e = test::ParameterErrorOf([] { SineSource<double>("ref", NAN, 1.0); });
  EXPECT_THAT(e, HasSubstr("amplitude = nan"));
  e = test::ParameterErrorOf([] { SineSource<double>("ref", 1.0, 1.0, INFINITY); });
  EXPECT_THAT(e, HasSubstr("phase [rad] = inf"));
  e = test::ParameterErrorOf([] { SineSource<double>("ref", 1.0, 1.0, 0.0, -INFINITY); });
  EXPECT_THAT(e, HasSubstr("offset = -inf"));
}

}  // namespace
}  // namespace forcesync::primitives
