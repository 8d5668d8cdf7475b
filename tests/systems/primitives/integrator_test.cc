#include "systems/primitives/integrator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant_source.h"
#include "systems/primitives/sine_source.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"
#include "tests/systems/primitives/primitives_test_util.h"

namespace forcesync::primitives {
namespace {

using ::testing::HasSubstr;

class IntegratorTest : public ::testing::TestWithParam<systems::IntegratorKind> {};

// a' = 2, a(0) = 1  →  a = 1 + 2t;   b' = (cos 3t, 2 cos t), b(0) = (−1, 0)  →  b = (−1 +
// sin(3t)/3, 2 sin t).
TEST_P(IntegratorTest, IntegratesToTheClosedForm) {
  systems::DiagramBuilder builder("d");
  auto* two = builder.AddSystem<ConstantSource<double>>("two", 2.0);
  auto* cosines = builder.AddSystem<SineSource<Eigen::Vector2d>>(
      "cosines", Eigen::Vector2d(1, 2), Eigen::Vector2d(3, 1), Eigen::Vector2d::Constant(M_PI / 2));
  auto* a = builder.AddSystem<Integrator<double>>("a", 1.0);
  auto* b = builder.AddSystem<Integrator<Eigen::Vector2d>>("b", Eigen::Vector2d(-1, 0));
  builder.Connect(two->get_output(), a->get_input());
  builder.Connect(cosines->get_output(), b->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram, test::TightConfig(GetParam()));
  systems::Logger log(0.1);
  log.AddPort(a->get_output(), "a");
  log.AddPort(b->get_output(), "b");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(2.0).ok());
  ASSERT_EQ(log.num_rows(), 21);
  for (int r = 0; r < log.num_rows(); ++r) {
    const double t = log.at(r, 0);
    EXPECT_NEAR(log.at(r, 1), 1.0 + 2.0 * t, 1e-10);
    EXPECT_NEAR(log.at(r, 2), -1.0 + std::sin(3.0 * t) / 3.0, 1e-7) << "t = " << t;
    EXPECT_NEAR(log.at(r, 3), 2.0 * std::sin(t), 1e-7) << "t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, IntegratorTest,
                         ::testing::ValuesIn(test::AllIntegratorKinds()), test::KindName);

TEST(IntegratorStateTest, NamesAndInitialState) {
  Integrator<Eigen::Vector2d> integrator("i", Eigen::Vector2d(3, 4));
  EXPECT_EQ(integrator.continuous_state_size(), 2);
  EXPECT_EQ(integrator.initial_continuous_state(), Eigen::Vector2d(3, 4));
  EXPECT_THAT(integrator.continuous_state_names(), ::testing::ElementsAre("x[0]", "x[1]"));
  EXPECT_FALSE(integrator.get_output().base().feedthrough().Reads(0));
}

TEST(IntegratorStateTest, RefusesNonFiniteInitialState) {
  const std::string e = test::ParameterErrorOf(
      [] { Integrator<Eigen::Vector2d>("position", Eigen::Vector2d(0, NAN)); });
  EXPECT_THAT(e, HasSubstr("Integrator 'position'"));
  EXPECT_THAT(e, HasSubstr("initial[1] = nan"));
}

}  // namespace
}  // namespace forcesync::primitives
