#include "systems/primitives/gain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/sine_source.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"
#include "tests/systems/primitives/primitives_test_util.h"

namespace forcesync::primitives {
namespace {

using ::testing::HasSubstr;

TEST(GainTest, ScalesASignalElementwise) {
  systems::DiagramBuilder builder("d");
  auto* sine = builder.AddSystem<SineSource<Eigen::Vector3d>>("sine", Eigen::Vector3d(1, 2, 3),
                                                              Eigen::Vector3d(1, 2, 3));
  auto* gain = builder.AddSystem<Gain<Eigen::Vector3d>>("gain", -2.5);
  builder.Connect(sine->get_output(), gain->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.05);
  log.AddPort(gain->get_output(), "y");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  ASSERT_EQ(log.num_rows(), 21);
  for (int r = 0; r < log.num_rows(); ++r)
    for (int i = 0; i < 3; ++i) {
      const double t = log.at(r, 0), a = i + 1.0;
      EXPECT_DOUBLE_EQ(log.at(r, 1 + i), -2.5 * a * std::sin(a * t));
    }
}

TEST(GainTest, KIsAContextParameter) {
  Gain<double> gain("gain", 3.0);
  auto context = gain.CreateDefaultContext();
  context->FixInputPort(gain.get_input(), 2.0);
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(gain.get_output()), 6.0);
  context->SetParameter(gain, "k", -0.5);
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(gain.get_output()), -1.0);
  EXPECT_TRUE(gain.get_output().base().feedthrough().Reads(gain.get_input().index()));
  EXPECT_TRUE(gain.get_output().base().feedthrough().time_invariant());
}

TEST(GainTest, RefusesNonFiniteK) {
  const std::string e = test::ParameterErrorOf([] { Gain<double>("kp", NAN); });
  EXPECT_THAT(e, HasSubstr("Gain 'kp'"));
  EXPECT_THAT(e, HasSubstr("k = nan"));
  EXPECT_THAT(e, HasSubstr("finite"));
  EXPECT_THAT(test::ParameterErrorOf([] { Gain<Eigen::Vector2d>("kp", -INFINITY); }),
              HasSubstr("k = -inf"));
}

}  // namespace
}  // namespace forcesync::primitives
