#include "systems/primitives/first_order_filter.h"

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

class FirstOrderFilterTest : public ::testing::TestWithParam<systems::IntegratorKind> {};

// Input (1, −3) from t = 0, y(0) = (0, 2):  y_i(t) = u_i + (y_i(0) − u_i) e^{−t/τ}.
TEST_P(FirstOrderFilterTest, StepResponseMatchesTheExponential) {
  constexpr double kTau = 0.2;
  systems::DiagramBuilder builder("d");
  auto* step = builder.AddSystem<ConstantSource<Eigen::Vector2d>>("u", Eigen::Vector2d(1, -3));
  auto* filter =
      builder.AddSystem<FirstOrderFilter<Eigen::Vector2d>>("filter", kTau, Eigen::Vector2d(0, 2));
  builder.Connect(step->get_output(), filter->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram, test::TightConfig(GetParam()));
  systems::Logger log(0.01);
  log.AddPort(filter->get_output(), "y");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.5).ok());
  ASSERT_EQ(log.num_rows(), 151);
  for (int r = 0; r < log.num_rows(); ++r) {
    const double t = log.at(r, 0), e = std::exp(-t / kTau);
    EXPECT_NEAR(log.at(r, 1), 1.0 - e, 1e-8) << "t = " << t;
    EXPECT_NEAR(log.at(r, 2), -3.0 + 5.0 * e, 1e-8) << "t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, FirstOrderFilterTest,
                         ::testing::ValuesIn(test::AllIntegratorKinds()), test::KindName);

TEST(FirstOrderFilterParameterTest, TauIsAContextParameter) {
  systems::DiagramBuilder builder("d");
  auto* step = builder.AddSystem<ConstantSource<double>>("u", 1.0);
  auto* filter = builder.AddSystem<FirstOrderFilter<double>>("filter", 1.0);
  builder.Connect(step->get_output(), filter->get_input());
  auto diagram = builder.Build();
  auto context = diagram->CreateDefaultContext();
  context->SetParameter(*filter, "tau", 0.05);
  systems::Simulator sim(*diagram, std::move(context),
                         test::TightConfig(systems::IntegratorKind::kCvodeBdf));
  ASSERT_TRUE(sim.AdvanceTo(0.1).ok());
  sim.context().EvalOutputs();  // outputs nothing integrates are not kept current while stepping
  EXPECT_NEAR(sim.context().GetOutput(filter->get_output()), 1.0 - std::exp(-2.0), 1e-8);
  EXPECT_THAT(filter->continuous_state_names(), ::testing::ElementsAre("y"));
  EXPECT_FALSE(filter->get_output().base().feedthrough().Reads(0));
}

TEST(FirstOrderFilterParameterTest, RefusesNonPositiveTau) {
  for (double tau : {0.0, -0.1, std::nan("")}) {
    const std::string e = test::ParameterErrorOf([&] { FirstOrderFilter<double>("lp", tau); });
    EXPECT_THAT(e, HasSubstr("FirstOrderFilter 'lp'"));
    EXPECT_THAT(e, HasSubstr("tau [s] = "));
    EXPECT_THAT(e, HasSubstr("> 0"));
  }
  EXPECT_THAT(test::ParameterErrorOf([] { FirstOrderFilter<double>("lp", -0.1); }),
              HasSubstr("tau [s] = -0.1"));
}

}  // namespace
}  // namespace forcesync::primitives
