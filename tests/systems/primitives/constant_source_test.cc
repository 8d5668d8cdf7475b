#include "systems/primitives/constant_source.h"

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

TEST(ConstantSourceTest, OutputsItsValueAtEveryTime) {
  systems::DiagramBuilder builder("d");
  auto* scalar = builder.AddSystem<ConstantSource<double>>("scalar", -2.5);
  auto* vector =
      builder.AddSystem<ConstantSource<Eigen::Vector2d>>("vector", Eigen::Vector2d(1.0, 3.0));
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.1);
  log.AddPort(scalar->get_output(), "s");
  log.AddPort(vector->get_output(), "v");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  ASSERT_EQ(log.num_rows(), 11);
  for (int r = 0; r < log.num_rows(); ++r) {
    EXPECT_EQ(log.at(r, 1), -2.5);
    EXPECT_EQ(log.at(r, 2), 1.0);
    EXPECT_EQ(log.at(r, 3), 3.0);
  }
}

TEST(ConstantSourceTest, HasNoInputsAndNoFeedthrough) {
  ConstantSource<double> source("c", 1.0);
  EXPECT_EQ(source.num_input_ports(), 0);
  EXPECT_FALSE(source.get_output().base().feedthrough().all());
  EXPECT_TRUE(source.get_output().base().feedthrough().inputs().empty());
  EXPECT_EQ(source.value(), 1.0);
}

TEST(ConstantSourceTest, RefusesNonFiniteValue) {
  const std::string e = test::ParameterErrorOf(
      [] { ConstantSource<Eigen::Vector2d>("c", Eigen::Vector2d(1.0, NAN)); });
  EXPECT_THAT(e, HasSubstr("ConstantSource 'c'"));
  EXPECT_THAT(e, HasSubstr("value[1] = nan"));
  EXPECT_THAT(e, HasSubstr("finite"));
  EXPECT_THAT(test::ParameterErrorOf([] { ConstantSource<double>("k", INFINITY); }),
              HasSubstr("value = inf"));
}

}  // namespace
}  // namespace forcesync::primitives
