#include "control/measurement_sampler.h"

#include <gtest/gtest.h>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/time_function_source.h"
#include "systems/simulation/simulator.h"

namespace forcesync::control {
namespace {

constexpr double kDt = 1e-3;

// Every output is the value of its input at the last tick t_k = k dt, held until t_{k+1}.
TEST(MeasurementSamplerTest, SamplesAtTicksAndHolds) {
  systems::DiagramBuilder b("loop");
  using primitives::TimeFunctionSource;
  auto* f = b.AddSystem<TimeFunctionSource<double>>("f", [](double t) { return -2.0 + 100 * t; });
  auto* X = b.AddSystem<TimeFunctionSource<Eigen::Vector2d>>(
      "X", [](double t) { return Eigen::Vector2d(0.2 + t, -t); });
  auto* V = b.AddSystem<TimeFunctionSource<Eigen::Vector2d>>(
      "V", [](double t) { return Eigen::Vector2d(1.0 + t, 3 * t); });
  auto* js = b.AddSystem<TimeFunctionSource<Eigen::Vector4d>>(
      "js", [](double t) { return Eigen::Vector4d(t, 2 * t, 3 * t, 4 * t); });
  auto* s = b.AddSystem<MeasurementSampler>("sampler", 0, kDt, 0.5);
  b.Connect(f->get_output(), s->get_force_input());
  b.Connect(X->get_output(), s->get_tip_position_input());
  b.Connect(V->get_output(), s->get_tip_velocity_input());
  b.Connect(js->get_output(), s->get_joint_state_input());
  auto diagram = b.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(kDt / 4);
  log.AddPort(s->get_force_output(), "f");
  log.AddPort(s->get_x_output(), "x");
  log.AddPort(s->get_xdot_output(), "xdot");
  log.AddPort(s->get_force_vector_output(), "F");
  log.AddPort(s->get_q_output(), "q");
  log.AddPort(s->get_qdot_output(), "qdot");
  log.AddPort(s->get_tip_position_output(), "X");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(3 * kDt).ok());
  for (int r = 0; r < log.num_rows(); ++r) {
    const double tk = (r / 4) * kDt;  // the last tick
    EXPECT_NEAR(log.at(r, log.ColumnIndex("f")), -2.0 + 100 * tk + 0.5, 1e-12) << r;
    EXPECT_NEAR(log.at(r, log.ColumnIndex("x")), 0.2 + tk, 1e-15) << r;
    EXPECT_NEAR(log.at(r, log.ColumnIndex("xdot")), 1.0 + tk, 1e-15) << r;
    EXPECT_NEAR(log.at(r, log.ColumnIndex("F[0]")), -2.0 + 100 * tk + 0.5, 1e-12) << r;
    EXPECT_EQ(log.at(r, log.ColumnIndex("F[1]")), 0.0) << r;
    EXPECT_NEAR(log.at(r, log.ColumnIndex("q[1]")), 2 * tk, 1e-15) << r;
    EXPECT_NEAR(log.at(r, log.ColumnIndex("qdot[0]")), 3 * tk, 1e-15) << r;
    EXPECT_NEAR(log.at(r, log.ColumnIndex("X[1]")), -tk, 1e-15) << r;
  }
}

TEST(MeasurementSamplerTest, AxisOneSelectsY) {
  MeasurementSampler s("sampler", 1);
  auto c = s.CreateDefaultContext();
  c->FixInputPort(s.get_force_input(), 1.5);
  c->FixInputPort(s.get_tip_position_input(), Eigen::Vector2d(0.1, 0.2));
  c->FixInputPort(s.get_tip_velocity_input(), Eigen::Vector2d(0.3, 0.4));
  c->FixInputPort(s.get_joint_state_input(), Eigen::Vector4d::Zero());
  systems::Simulator sim(s, std::move(c));
  ASSERT_TRUE(sim.AdvanceTo(0.0).ok());
  sim.context().EvalOutputs();
  EXPECT_EQ(sim.context().GetOutput(s.get_x_output()), 0.2);
  EXPECT_EQ(sim.context().GetOutput(s.get_xdot_output()), 0.4);
  EXPECT_EQ(sim.context().GetOutput(s.get_force_vector_output()), Eigen::Vector2d(0.0, 1.5));
}

TEST(MeasurementSamplerTest, RefusesBadParameters) {
  EXPECT_THROW(MeasurementSampler("s", 2), systems::ParameterError);
  EXPECT_THROW(MeasurementSampler("s", 0, 0.0), systems::ParameterError);
  EXPECT_THROW(MeasurementSampler("s", 0, 1e-3, NAN), systems::ParameterError);
}

}  // namespace
}  // namespace forcesync::control
