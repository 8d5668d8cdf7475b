#include "systems/primitives/step_source.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/integrator.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"
#include "tests/systems/primitives/primitives_test_util.h"

namespace forcesync::primitives {
namespace {

using ::testing::HasSubstr;

TEST(StepSourceTest, JumpsAtTheStepTime) {
  systems::DiagramBuilder builder("d");
  auto* step = builder.AddSystem<StepSource<Eigen::Vector2d>>("step", 0.5, Eigen::Vector2d(1, 2),
                                                              Eigen::Vector2d(-3, 4));
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.125);
  log.AddPort(step->get_output(), "y");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  ASSERT_EQ(log.num_rows(), 9);
  for (int r = 0; r < log.num_rows(); ++r) {
    const bool after = log.at(r, 0) >= 0.5;
    EXPECT_EQ(log.at(r, 1), after ? -3.0 : 1.0) << "t = " << log.at(r, 0);
    EXPECT_EQ(log.at(r, 2), after ? 4.0 : 2.0) << "t = " << log.at(r, 0);
  }
  EXPECT_EQ(sim.stats().events, 1);
}

TEST(StepSourceTest, ContextEvaluatedByHandAfterTheStepShowsTheFinalValue) {
  StepSource<double> step("step", 2.0, 1.0, 5.0);
  auto context = step.CreateDefaultContext();
  context->SetTime(1.999);
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(step.get_output()), 1.0);
  context->SetTime(2.001);
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(step.get_output()), 5.0);
}

TEST(StepSourceTest, NegativeStepTimeIsAlwaysFinal) {
  systems::DiagramBuilder builder("d");
  auto* step = builder.AddSystem<StepSource<double>>("step", -1.0, 1.0, 7.0);
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.5);
  log.AddPort(step->get_output(), "y");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  for (int r = 0; r < log.num_rows(); ++r) EXPECT_EQ(log.at(r, 1), 7.0);
  EXPECT_EQ(sim.stats().events, 0);
}

// The step is an event, so every integrator lands on it and integrates the ramp exactly.
class StepSourceIntegratedTest : public ::testing::TestWithParam<systems::IntegratorKind> {};

TEST_P(StepSourceIntegratedTest, IntegralIsAnExactRamp) {
  systems::DiagramBuilder builder("d");
  auto* step = builder.AddSystem<StepSource<double>>("step", 0.3, 0.0, 2.0);
  auto* integral = builder.AddSystem<Integrator<double>>("integral");
  builder.Connect(step->get_output(), integral->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram, test::TightConfig(GetParam()));
  systems::Logger log(0.05);
  log.AddPort(integral->get_output(), "x");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  ASSERT_EQ(log.num_rows(), 21);
  for (int r = 0; r < log.num_rows(); ++r) {
    const double t = log.at(r, 0);
    EXPECT_NEAR(log.at(r, 1), t < 0.3 ? 0.0 : 2.0 * (t - 0.3), 1e-12) << "t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, StepSourceIntegratedTest,
                         ::testing::ValuesIn(test::AllIntegratorKinds()), test::KindName);

TEST(StepSourceTest, RefusesNonFiniteParameters) {
  std::string e = test::ParameterErrorOf([] { StepSource<double>("s", NAN, 0.0, 1.0); });
  EXPECT_THAT(e, HasSubstr("StepSource 's'"));
  EXPECT_THAT(e, HasSubstr("step_time [s] = nan"));
  EXPECT_THAT(e, HasSubstr("finite"));
  e = test::ParameterErrorOf([] { StepSource<double>("s", 1.0, INFINITY, 1.0); });
  EXPECT_THAT(e, HasSubstr("initial = inf"));
  e = test::ParameterErrorOf([] {
    StepSource<Eigen::Vector2d>("s", 1.0, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, NAN));
  });
  EXPECT_THAT(e, HasSubstr("final[1] = nan"));
}

}  // namespace
}  // namespace forcesync::primitives
