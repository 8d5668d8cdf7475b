#include "systems/primitives/second_order_filter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant_source.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"
#include "tests/systems/primitives/primitives_test_util.h"

namespace forcesync::primitives {
namespace {

using ::testing::HasSubstr;

/// Runs a unit step from rest through a SecondOrderFilter<double>; logs y, ẏ, ÿ every 10 ms.
void RunStep(double omega, double zeta, systems::IntegratorKind kind, systems::Logger* log) {
  systems::DiagramBuilder builder("d");
  auto* step = builder.AddSystem<ConstantSource<double>>("u", 1.0);
  auto* filter = builder.AddSystem<SecondOrderFilter<double>>("filter", omega, zeta);
  builder.Connect(step->get_output(), filter->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram, test::TightConfig(kind));
  log->AddPort(filter->get_output(), "y");
  log->AddPort(filter->get_ydot_output(), "ydot");
  log->AddPort(filter->get_yddot_output(), "yddot");
  sim.AddLogger(log);
  ASSERT_TRUE(sim.AdvanceTo(2.0).ok());
  ASSERT_EQ(log->num_rows(), 201);
}

class SecondOrderFilterTest : public ::testing::TestWithParam<systems::IntegratorKind> {};

// ζ = 1: y = 1 − (1 + ωt) e^{−ωt},  ẏ = ω² t e^{−ωt},  ÿ = ω² (1 − ωt) e^{−ωt}.
TEST_P(SecondOrderFilterTest, CriticallyDampedStepResponse) {
  constexpr double w = 5.0;
  systems::Logger log(0.01);
  RunStep(w, 1.0, GetParam(), &log);
  for (int r = 0; r < log.num_rows(); ++r) {
    const double t = log.at(r, 0), e = std::exp(-w * t);
    EXPECT_NEAR(log.at(r, 1), 1.0 - (1.0 + w * t) * e, 1e-8) << "t = " << t;
    EXPECT_NEAR(log.at(r, 2), w * w * t * e, 1e-7) << "t = " << t;
    EXPECT_NEAR(log.at(r, 3), w * w * (1.0 - w * t) * e, 1e-6) << "t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, SecondOrderFilterTest,
                         ::testing::ValuesIn(test::AllIntegratorKinds()), test::KindName);

// ζ < 1: y = 1 − e^{−ζωt} (cos ω_d t + ζ/√(1−ζ²) sin ω_d t), ω_d = ω √(1−ζ²).
TEST(SecondOrderFilterShapeTest, UnderdampedStepResponse) {
  constexpr double w = 8.0, z = 0.3;
  const double wd = w * std::sqrt(1 - z * z);
  systems::Logger log(0.01);
  RunStep(w, z, systems::IntegratorKind::kDopri5, &log);
  for (int r = 0; r < log.num_rows(); ++r) {
    const double t = log.at(r, 0);
    const double y = 1.0 - std::exp(-z * w * t) *
                               (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t));
    EXPECT_NEAR(log.at(r, 1), y, 1e-8) << "t = " << t;
  }
}

TEST(SecondOrderFilterShapeTest, OnlyTheAccelerationHasFeedthrough) {
  SecondOrderFilter<Eigen::Vector2d> filter("f", 10.0, 0.7);
  EXPECT_FALSE(filter.get_output().base().feedthrough().Reads(0));
  EXPECT_FALSE(filter.get_ydot_output().base().feedthrough().Reads(0));
  EXPECT_TRUE(filter.get_yddot_output().base().feedthrough().Reads(0));
  EXPECT_THAT(filter.continuous_state_names(),
              ::testing::ElementsAre("y[0]", "y[1]", "ydot[0]", "ydot[1]"));
  // ÿ = ω²(u − y) − 2ζω ẏ at a given state.
  auto context = filter.CreateDefaultContext();
  context->SetContinuousState(filter, Eigen::Vector4d(1, 2, 3, 4));
  context->FixInputPort(filter.get_input(), Eigen::Vector2d(0.5, -1));
  context->EvalOutputs();
  EXPECT_TRUE(context->GetOutput(filter.get_yddot_output())
                  .isApprox(100.0 * Eigen::Vector2d(-0.5, -3) - 14.0 * Eigen::Vector2d(3, 4)));
  EXPECT_EQ(context->GetOutput(filter.get_ydot_output()), Eigen::Vector2d(3, 4));
}

TEST(SecondOrderFilterShapeTest, RefusesNonPositiveOmegaOrZeta) {
  std::string e = test::ParameterErrorOf([] { SecondOrderFilter<double>("shaper", 0.0, 1.0); });
  EXPECT_THAT(e, HasSubstr("SecondOrderFilter 'shaper'"));
  EXPECT_THAT(e, HasSubstr("omega_n [rad/s] = 0"));
  EXPECT_THAT(e, HasSubstr("> 0"));
  e = test::ParameterErrorOf([] { SecondOrderFilter<double>("shaper", 10.0, -0.5); });
  EXPECT_THAT(e, HasSubstr("zeta = -0.5"));
  EXPECT_THAT(e, HasSubstr("> 0"));
  e = test::ParameterErrorOf([] { SecondOrderFilter<double>("shaper", 10.0, 1.0, 0.0, INFINITY); });
  EXPECT_THAT(e, HasSubstr("initial_ydot = inf"));
}

}  // namespace
}  // namespace forcesync::primitives
