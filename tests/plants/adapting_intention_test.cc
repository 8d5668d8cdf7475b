#include "plants/adapting_intention.h"

#include <gtest/gtest.h>

#include <cmath>

#include "systems/framework/framework_error.h"
#include "systems/simulation/simulator.h"

namespace forcesync::plants {
namespace {

// x_h at t with a constant nominal intention and the robot held at `x`.
double IntentionAt(double rate, double nominal, double x, double t) {
  const AdaptingIntention human("human", rate);
  auto context = human.CreateDefaultContext();
  context->FixInputPort(human.get_nominal_input(), nominal);
  context->FixInputPort(human.get_position_input(), x);
  systems::SimulatorConfig config;
  config.integrator = systems::IntegratorKind::kRk4;
  config.settings.fixed_step = 1e-4;
  systems::Simulator simulator(human, std::move(context), config);
  const systems::SimulationStatus status = simulator.AdvanceTo(t);
  EXPECT_TRUE(status.ok()) << status.message;
  simulator.context().EvalOutputs();
  return simulator.context().GetOutput(human.get_intention_output());
}

TEST(AdaptingIntentionTest, WithoutAdaptationTheIntentionIsTheNominalOne) {
  EXPECT_DOUBLE_EQ(IntentionAt(0.0, 0.25, 0.1, 3.0), 0.25);
}

TEST(AdaptingIntentionTest, TheIntentionRelaxesTowardsTheRobotWithTimeConstantOneOverRate) {
  // Nominal and robot fixed: dx_h/dt = rate (x − x_h), so x_h = x + (x_h0 − x) e^{−rate t}.
  EXPECT_NEAR(IntentionAt(2.0, 0.25, 0.1, 1.0), 0.1 + 0.15 * std::exp(-2.0), 1e-10);
  EXPECT_NEAR(IntentionAt(0.5, -0.2, 0.3, 4.0), 0.3 - 0.5 * std::exp(-2.0), 1e-10);
}

TEST(AdaptingIntentionTest, RefusesANegativeRate) {
  EXPECT_THROW(AdaptingIntention("h", -1.0), systems::ParameterError);
  EXPECT_THROW(AdaptingIntention("h", std::nan("")), systems::ParameterError);
}

}  // namespace
}  // namespace forcesync::plants
