#include "systems/primitives/time_function_source.h"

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

TEST(TimeFunctionSourceTest, OutputsTheFunctionAndIntegratesToItsAntiderivative) {
  systems::DiagramBuilder builder("d");
  auto* f = builder.AddSystem<TimeFunctionSource<Eigen::Vector2d>>(
      "f", [](double t) { return Eigen::Vector2d(t * t, std::cos(t)); });
  auto* integral = builder.AddSystem<Integrator<Eigen::Vector2d>>("integral");
  builder.Connect(f->get_output(), integral->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram, test::TightConfig(systems::IntegratorKind::kCvodeBdf));
  systems::Logger log(0.1);
  log.AddPort(f->get_output(), "f");
  log.AddPort(integral->get_output(), "x");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(2.0).ok());
  ASSERT_EQ(log.num_rows(), 21);
  for (int r = 0; r < log.num_rows(); ++r) {
    const double t = log.at(r, 0);
    EXPECT_EQ(log.at(r, 1), t * t);
    EXPECT_EQ(log.at(r, 2), std::cos(t));
    EXPECT_NEAR(log.at(r, 3), t * t * t / 3.0, 1e-8);
    EXPECT_NEAR(log.at(r, 4), std::sin(t), 1e-8);
  }
}

TEST(TimeFunctionSourceTest, RefusesAnEmptyFunction) {
  const std::string e =
      test::ParameterErrorOf([] { TimeFunctionSource<double>("human", nullptr); });
  EXPECT_THAT(e, HasSubstr("TimeFunctionSource 'human'"));
  EXPECT_THAT(e, HasSubstr("function = (empty)"));
}

}  // namespace
}  // namespace forcesync::primitives
