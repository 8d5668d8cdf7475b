// Sampled-data loops: discrete primitives around a continuous Integrator, against the closed-form
// discrete solution, with every integrator.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/delay_line.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/integrator.h"
#include "systems/primitives/zero_order_hold.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"
#include "tests/systems/primitives/primitives_test_util.h"

namespace forcesync::primitives {
namespace {

constexpr double kDt = 0.01, kK = 20.0, kX0 = 1.0;

class SampledDataTest : public ::testing::TestWithParam<systems::IntegratorKind> {};

// x' = u, u(t) = −K x_k on [t_k, t_{k+1}):  x_{k+1} = (1 − K dt) x_k, and x is linear in between:
// x(t) = x_k (1 − K (t − t_k)).
TEST_P(SampledDataTest, ZeroOrderHoldAndGainAroundAnIntegrator) {
  systems::DiagramBuilder builder("loop");
  auto* plant = builder.AddSystem<Integrator<double>>("plant", kX0);
  auto* sampler = builder.AddSystem<ZeroOrderHold<double>>("sampler", kDt);
  auto* gain = builder.AddSystem<Gain<double>>("gain", -kK);
  builder.Connect(plant->get_output(), sampler->get_input());
  builder.Connect(sampler->get_output(), gain->get_input());
  builder.Connect(gain->get_output(), plant->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram, test::TightConfig(GetParam()));
  systems::Logger at_samples(kDt);
  at_samples.AddPort(plant->get_output(), "x");
  at_samples.AddPort(sampler->get_output(), "x_k");
  systems::Logger between(kDt / 4);
  between.AddPort(plant->get_output(), "x");
  sim.AddLogger(&at_samples);
  sim.AddLogger(&between);
  ASSERT_TRUE(sim.AdvanceTo(0.5).ok());

  ASSERT_EQ(at_samples.num_rows(), 51);
  double x_k = kX0;
  for (int k = 0; k < at_samples.num_rows(); ++k) {
    EXPECT_NEAR(at_samples.at(k, 1), x_k, 1e-12 * kX0) << "k = " << k;
    EXPECT_NEAR(at_samples.at(k, 2), x_k, 1e-12 * kX0) << "k = " << k;
    x_k *= 1.0 - kK * kDt;
  }
  ASSERT_EQ(between.num_rows(), 201);
  for (int r = 0; r < between.num_rows(); ++r) {
    const double t = between.at(r, 0);
    const double t_k = test::LastSampleTime(t, kDt, 0.0);
    const double held = kX0 * std::pow(1.0 - kK * kDt, std::round(t_k / kDt));
    EXPECT_NEAR(between.at(r, 1), held * (1.0 - kK * (t - t_k)), 1e-12) << "t = " << t;
  }
  EXPECT_EQ(sim.stats().events, 51);
}

// With one sample of computation delay, u_k = −K x_{k−1}:  x_{k+1} = x_k − K dt x_{k−1}, x_{−1} :=
// 0 (the DelayLine's initial memory).
TEST_P(SampledDataTest, OneSampleDelayInTheLoop) {
  systems::DiagramBuilder builder("loop");
  auto* plant = builder.AddSystem<Integrator<double>>("plant", kX0);
  auto* delay = builder.AddSystem<DelayLine<double>>("delay", kDt, 1);
  auto* gain = builder.AddSystem<Gain<double>>("gain", -kK);
  builder.Connect(plant->get_output(), delay->get_input());
  builder.Connect(delay->get_output(), gain->get_input());
  builder.Connect(gain->get_output(), plant->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram, test::TightConfig(GetParam()));
  systems::Logger log(kDt);
  log.AddPort(plant->get_output(), "x");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(0.5).ok());
  ASSERT_EQ(log.num_rows(), 51);
  double previous = 0.0, x = kX0;
  for (int k = 0; k < log.num_rows(); ++k) {
    EXPECT_NEAR(log.at(k, 1), x, 1e-12) << "k = " << k;
    const double next = x - kK * kDt * previous;
    previous = x;
    x = next;
  }
}

INSTANTIATE_TEST_SUITE_P(AllIntegrators, SampledDataTest,
                         ::testing::ValuesIn(test::AllIntegratorKinds()), test::KindName);

}  // namespace
}  // namespace forcesync::primitives
