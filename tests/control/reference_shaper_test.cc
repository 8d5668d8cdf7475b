#include "control/reference_shaper.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/simulation/simulator.h"

namespace forcesync::control {
namespace {

constexpr double kDt = 1e-3;

// A held step is exact under the ZOH discretisation: the samples are the continuous critically
// damped response e(t) = e0 (1 + ω t) e^{−ω t}, ė = −e0 ω² t e^{−ω t}, and the acceleration output
// is ω² (x_d − x_r) − 2 ω ẋ_r at the tick.
TEST(ReferenceShaperTest, StepResponseIsTheCriticallyDampedSolutionAtTicks) {
  const double w = 25.0;
  const Eigen::Vector2d start(0.2, 0.0), target(0.25, -0.05);
  ReferenceShaper<2> shaper("shaper", w, start, kDt);
  auto context = shaper.CreateDefaultContext();
  context->FixInputPort(shaper.get_input(), target);
  systems::Simulator sim(shaper, std::move(context));
  systems::Logger log(kDt);
  log.AddPort(shaper.get_position_output(), "x");
  log.AddPort(shaper.get_velocity_output(), "v");
  log.AddPort(shaper.get_acceleration_output(), "a");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(400 * kDt).ok());
  for (int k = 0; k < log.num_rows(); ++k) {
    const double t = k * kDt;
    for (int i = 0; i < 2; ++i) {
      const double e0 = start[i] - target[i];
      const double x = target[i] + e0 * (1 + w * t) * std::exp(-w * t);
      const double v = -e0 * w * w * t * std::exp(-w * t);
      EXPECT_NEAR(log.at(k, 1 + i), x, 1e-15) << "k = " << k;
      EXPECT_NEAR(log.at(k, 3 + i), v, 1e-13) << "k = " << k;
      EXPECT_NEAR(log.at(k, 5 + i), w * w * (target[i] - x) - 2 * w * v, 1e-10) << "k = " << k;
    }
  }
  // Tick 0: the state is the start (no jump), the acceleration already sees the command.
  EXPECT_EQ(log.at(0, 1), 0.2);
  EXPECT_NEAR(log.at(0, 5), w * w * 0.05, 1e-12);
}

// The recipe's closed-form update (§4 stage 4), with a command that changes every tick.
TEST(ReferenceShaperTest, MatchesRecipeClosedFormWithVaryingCommand) {
  const double w = 30.0;
  ReferenceShaper<2> shaper("shaper", w, Eigen::Vector2d(0.2, 0.0), kDt);
  systems::Simulator sim(shaper, shaper.CreateDefaultContext());
  const double a = std::exp(-w * kDt);
  double x = 0.2, v = 0.0;
  for (int k = 0; k < 100; ++k) {
    const double xd = 0.2 + 0.01 * std::sin(0.2 * k) + (k % 7 == 0 ? 0.003 : 0.0);
    sim.context().FixInputPort(shaper.get_input(), Eigen::Vector2d(xd, 0.0));
    ASSERT_TRUE(sim.AdvanceTo(k * kDt).ok());
    sim.context().EvalOutputs();
    const auto& c = sim.context();
    EXPECT_NEAR(c.GetOutput(shaper.get_position_output())[0], x, 1e-13) << k;  // rounding drift
    EXPECT_NEAR(c.GetOutput(shaper.get_velocity_output())[0], v, 1e-11) << k;
    EXPECT_NEAR(c.GetOutput(shaper.get_acceleration_output())[0], w * w * (xd - x) - 2 * w * v,
                1e-10)
        << k;
    const double nx = a * (1 + w * kDt) * x + a * kDt * v + (1 - a * (1 + w * kDt)) * xd;
    const double nv = -a * w * w * kDt * x + a * (1 - w * kDt) * v + a * w * w * kDt * xd;
    x = nx;
    v = nv;
  }
}

TEST(ReferenceShaperTest, OmegaSetInContextIsUsed) {
  ReferenceShaper<2> shaper("shaper", 25.0, Eigen::Vector2d(0.0, 0.0), kDt);
  auto context = shaper.CreateDefaultContext();
  context->SetParameter(shaper, "omega", 50.0);
  context->FixInputPort(shaper.get_input(), Eigen::Vector2d(1.0, 0.0));
  systems::Simulator sim(shaper, std::move(context));
  ASSERT_TRUE(sim.AdvanceTo(100 * kDt).ok());
  sim.context().EvalOutputs();
  const double t = 0.1, w = 50.0;
  EXPECT_NEAR(sim.context().GetOutput(shaper.get_position_output())[0],
              1.0 - (1 + w * t) * std::exp(-w * t), 1e-14);
}

TEST(ReferenceShaperTest, RefusesBadParameters) {
  try {
    ReferenceShaper<2>("shaper", 0.0, Eigen::Vector2d::Zero());
    FAIL();
  } catch (const systems::ParameterError& e) {
    EXPECT_THAT(e.what(),
                ::testing::AllOf(::testing::HasSubstr("ReferenceShaper 'shaper'"),
                                 ::testing::HasSubstr("omega"), ::testing::HasSubstr("> 0")));
  }
  EXPECT_THROW(ReferenceShaper<2>("s", 25.0, Eigen::Vector2d(NAN, 0)), systems::ParameterError);
  EXPECT_THROW(ReferenceShaper<2>("s", 25.0, Eigen::Vector2d::Zero(), 0.0),
               systems::ParameterError);
}

}  // namespace
}  // namespace forcesync::control

namespace forcesync::control {
namespace {

// The one-axis shaper (a joint's angle) computes the same series as one component of the planar
// one.
TEST(ReferenceShaperTest, OneAxisEqualsOneComponentOfTwo) {
  ReferenceShaper<1> one("one", 25.0, 0.1, kDt);
  ReferenceShaper<2> two("two", 25.0, Eigen::Vector2d(0.1, 0.0), kDt);
  systems::Simulator a(one, one.CreateDefaultContext()), b(two, two.CreateDefaultContext());
  for (int k = 0; k < 200; ++k) {
    const double xd = 0.1 + 0.05 * std::sin(0.05 * k);
    a.context().FixInputPort(one.get_input(), xd);
    b.context().FixInputPort(two.get_input(), Eigen::Vector2d(xd, 0.0));
    ASSERT_TRUE(a.AdvanceTo(k * kDt).ok());
    ASSERT_TRUE(b.AdvanceTo(k * kDt).ok());
    EXPECT_EQ(a.context().GetOutput(one.get_position_output()),
              b.context().GetOutput(two.get_position_output())[0]);
    EXPECT_EQ(a.context().GetOutput(one.get_acceleration_output()),
              b.context().GetOutput(two.get_acceleration_output())[0]);
  }
  EXPECT_EQ(one.discrete_state_names(), (std::vector<std::string>{"x_r", "xdot_r"}));
}

}  // namespace
}  // namespace forcesync::control
