#include "systems/primitives/adder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant_source.h"
#include "systems/primitives/sine_source.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"
#include "tests/systems/primitives/primitives_test_util.h"

namespace forcesync::primitives {
namespace {

using ::testing::HasSubstr;

TEST(AdderTest, AppliesTheSigns) {
  systems::DiagramBuilder builder("d");
  auto* a = builder.AddSystem<ConstantSource<Eigen::Vector2d>>("a", Eigen::Vector2d(1, 2));
  auto* b = builder.AddSystem<ConstantSource<Eigen::Vector2d>>("b", Eigen::Vector2d(10, 20));
  auto* c = builder.AddSystem<SineSource<Eigen::Vector2d>>("c", 1.0, 1.0);
  auto* sum = builder.AddSystem<Adder<Eigen::Vector2d>>("sum", "+-+");
  ASSERT_EQ(sum->num_inputs(), 3);
  builder.Connect(a->get_output(), sum->get_input(0));
  builder.Connect(b->get_output(), sum->get_input(1));
  builder.Connect(c->get_output(), sum->get_input(2));
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.25);
  log.AddPort(sum->get_output(), "y");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(2.0).ok());
  ASSERT_EQ(log.num_rows(), 9);
  for (int r = 0; r < log.num_rows(); ++r) {
    const double s = std::sin(log.at(r, 0));
    EXPECT_DOUBLE_EQ(log.at(r, 1), 1.0 - 10.0 + s);
    EXPECT_DOUBLE_EQ(log.at(r, 2), 2.0 - 20.0 + s);
  }
}

TEST(AdderTest, SingleNegativeInputNegates) {
  Adder<double> negate("negate", "-");
  auto context = negate.CreateDefaultContext();
  context->FixInputPort(negate.get_input(0), 4.0);
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(negate.get_output()), -4.0);
  EXPECT_EQ(negate.get_input(0).name(), "u0");
}

TEST(AdderTest, HasFeedthroughFromEveryInput) {
  Adder<double> sum("sum", "++-");
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(sum.get_output().base().feedthrough().Reads(i));
}

TEST(AdderTest, RefusesEmptyOrInvalidSigns) {
  std::string e = test::ParameterErrorOf([] { Adder<double>("error", ""); });
  EXPECT_THAT(e, HasSubstr("Adder 'error'"));
  EXPECT_THAT(e, HasSubstr("signs = \"\""));
  EXPECT_THAT(e, HasSubstr("'+' and '-'"));
  e = test::ParameterErrorOf([] { Adder<double>("error", "+*"); });
  EXPECT_THAT(e, HasSubstr("signs = \"+*\""));
  e = test::ParameterErrorOf([] { Adder<Eigen::Vector2d>("error", "+ -"); });
  EXPECT_THAT(e, HasSubstr("signs = \"+ -\""));
}

}  // namespace
}  // namespace forcesync::primitives
