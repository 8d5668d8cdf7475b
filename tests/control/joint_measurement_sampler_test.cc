#include "control/joint_measurement_sampler.h"

#include <gtest/gtest.h>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/time_function_source.h"
#include "systems/simulation/simulator.h"

namespace forcesync::control {
namespace {

constexpr double kDt = 1e-3;

// Every output is its input at the last tick t_k = k dt, held until t_{k+1}.
TEST(JointMeasurementSamplerTest, SamplesAtTicksAndHolds) {
  systems::DiagramBuilder b("loop");
  using primitives::TimeFunctionSource;
  auto* tau = b.AddSystem<TimeFunctionSource<double>>("tau", [](double t) { return -0.3 + 7 * t; });
  auto* th = b.AddSystem<TimeFunctionSource<double>>("theta", [](double t) { return 0.1 + 2 * t; });
  auto* w = b.AddSystem<TimeFunctionSource<double>>("rate", [](double t) { return 5 * t * t; });
  auto* s = b.AddSystem<JointMeasurementSampler>("sensor", kDt);
  b.Connect(tau->get_output(), s->get_external_torque_input());
  b.Connect(th->get_output(), s->get_angle_input());
  b.Connect(w->get_output(), s->get_angular_velocity_input());
  auto diagram = b.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(kDt / 4);
  log.AddPort(s->get_force_output(), "f");
  log.AddPort(s->get_x_output(), "x");
  log.AddPort(s->get_xdot_output(), "xdot");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(3 * kDt).ok());
  ASSERT_EQ(log.num_rows(), 13);
  for (int r = 0; r < log.num_rows(); ++r) {
    const double tk = (r / 4) * kDt;
    EXPECT_NEAR(log.at(r, 1), -0.3 + 7 * tk, 1e-15) << r;
    EXPECT_NEAR(log.at(r, 2), 0.1 + 2 * tk, 1e-15) << r;
    EXPECT_NEAR(log.at(r, 3), 5 * tk * tk, 1e-15) << r;
  }
}

TEST(JointMeasurementSamplerTest, PortNamesAreTheOuterLoopsAndOutputsHoldState) {
  const JointMeasurementSampler s("sensor", 2e-3);
  EXPECT_EQ(s.input_port(0).name(), "external_torque");
  EXPECT_EQ(s.input_port(1).name(), "angle");
  EXPECT_EQ(s.input_port(2).name(), "angular_velocity");
  ASSERT_EQ(s.num_output_ports(), 3);
  EXPECT_EQ(s.output_port(0).name(), "f");
  EXPECT_EQ(s.output_port(1).name(), "x");
  EXPECT_EQ(s.output_port(2).name(), "xdot");
  for (int k = 0; k < 3; ++k) {
    EXPECT_FALSE(s.output_port(k).feedthrough().all());
    EXPECT_TRUE(s.output_port(k).feedthrough().inputs().empty());
    EXPECT_TRUE(s.output_port(k).feedthrough().time_invariant());
  }
  EXPECT_EQ(s.discrete_state_size(), 0);  // sample and hold: nothing the future needs
  EXPECT_EQ(s.cache_size(), 3);
  ASSERT_EQ(s.periodic_updates().size(), 1u);
  EXPECT_EQ(s.periodic_updates()[0].period, 2e-3);
  EXPECT_THROW(JointMeasurementSampler("bad", 0.0), systems::ParameterError);
}

}  // namespace
}  // namespace forcesync::control
