// Every control block whose parameters can be changed during a run keeps its outputs continuous
// across a change (docs/live.md, "Parameters"): each parameter of each block changed at a tick
// of a real Simulator run, the outputs compared tick by tick with the unchanged run
// (tests/support/bumpless_check.h). Parameters an output reads algebraically are ramped over
// systems::kBumplessRampTime; the others are absorbed by the block's state (the impedance filter
// recomputes Φ, Γ in its OnParameterChanged hook).
#include <gtest/gtest.h>

#include <memory>

#include "control/adaptive_estimator.h"
#include "control/adaptive_inner_loop.h"
#include "control/fixed_rest_position.h"
#include "control/impedance_filter.h"
#include "control/joint_computed_torque_current.h"
#include "control/joint_velocity_setpoint.h"
#include "control/learning_estimator.h"
#include "control/measurement_sampler.h"
#include "control/rbf_estimator.h"
#include "control/reference_shaper.h"
#include "control/two_link_regressor.h"
#include "systems/primitives/sine_source.h"
#include "tests/support/bumpless_check.h"

namespace forcesync::control {
namespace {

using primitives::SineSource;
using systems::DiagramBuilder;
using systems::Logger;
using test::BumplessCase;

/// A sine source of its own per input, with a distinct frequency.
template <typename T>
const systems::OutputPort<T>& Sine(DiagramBuilder& b, const std::string& name, double amplitude,
                                   double omega, double offset = 0.0) {
  if constexpr (std::is_same_v<T, double>) {
    return b.AddSystem<SineSource<double>>(name, amplitude, omega, 0.3, offset)->get_output();
  } else {
    return b.AddSystem<SineSource<T>>(name, amplitude, omega, 0.3, offset)->get_output();
  }
}

void Filter(DiagramBuilder& b, Logger& log) {
  auto* f = b.AddSystem<ImpedanceFilter<1>>("filter", 1.5, 150.0, 20.0);
  b.Connect(Sine<double>(b, "f", 5.0, 6.0), f->get_input());
  log.AddPort(f->get_output(), "f_filtered");
  log.AddPort(f->get_derivative_output(), "f_filtered_dot");
}

void Shaper(DiagramBuilder& b, Logger& log) {
  auto* s = b.AddSystem<ReferenceShaper<1>>("shaper", 25.0, 0.0);
  b.Connect(Sine<double>(b, "x_d", 0.1, 4.0), s->get_input());
  log.AddPort(s->get_position_output(), "X_r");
  log.AddPort(s->GetOutputPort<double>("Xdot_r"), "Xdot_r");
  log.AddPort(s->GetOutputPort<double>("Xddot_r"), "Xddot_r");
}

void Rest(DiagramBuilder& b, Logger& log) {
  auto* r = b.AddSystem<FixedRestPosition>("rest", 0.2);
  b.Connect(Sine<double>(b, "f_filtered", 0.01, 5.0), r->GetInputPort<double>("f_filtered"));
  log.AddPort(r->GetOutputPort<double>("x0"), "x0");
  log.AddPort(r->GetOutputPort<double>("x_d"), "x_d");
}

void Sampler(DiagramBuilder& b, Logger& log) {
  auto* s = b.AddSystem<MeasurementSampler>("sampler");
  b.Connect(Sine<double>(b, "f", 3.0, 5.0), s->GetInputPort<double>("f_measured"));
  b.Connect(Sine<Eigen::Vector2d>(b, "x", 0.1, 2.0, 0.2),
            s->GetInputPort<Eigen::Vector2d>("tip_position"));
  b.Connect(Sine<Eigen::Vector2d>(b, "v", 0.2, 2.0),
            s->GetInputPort<Eigen::Vector2d>("tip_velocity"));
  b.Connect(Sine<Eigen::Vector4d>(b, "js", 0.5, 1.0),
            s->GetInputPort<Eigen::Vector4d>("joint_state"));
  log.AddPort(s->GetOutputPort<double>("f"), "f");
}

void VelocitySetpoint(DiagramBuilder& b, Logger& log) {
  auto* s = b.AddSystem<JointVelocitySetpoint>("setpoint", 10.0);
  b.Connect(Sine<double>(b, "theta_r", 0.5, 2.0), s->GetInputPort<double>("theta_r"));
  b.Connect(Sine<double>(b, "thetadot_r", 1.0, 2.0), s->GetInputPort<double>("thetadot_r"));
  b.Connect(Sine<double>(b, "theta", 0.4, 2.5), s->GetInputPort<double>("theta"));
  log.AddPort(s->GetOutputPort<double>("velocity_setpoint"), "velocity_setpoint");
}

void ComputedTorque(DiagramBuilder& b, Logger& log) {
  auto* s = b.AddSystem<JointComputedTorqueCurrent>("current", JointComputedTorqueSettings{});
  const char* inputs[] = {"theta_r", "thetadot_r", "thetaddot_r",
                          "theta",   "thetadot",   "external_torque"};
  for (int i = 0; i < 6; ++i)
    b.Connect(Sine<double>(b, std::string("src_") + inputs[i], 0.3 + 0.1 * i, 1.0 + 0.7 * i),
              s->GetInputPort<double>(inputs[i]));
  log.AddPort(s->GetOutputPort<double>("current_setpoint"), "current_setpoint");
}

template <typename Estimator>
void ConnectEstimatorInputs(DiagramBuilder& b, Estimator* e) {
  b.Connect(Sine<double>(b, "f", 4.0, 3.0), e->get_force_input());
  b.Connect(Sine<double>(b, "x", 0.1, 2.0, 0.2), e->get_x_input());
  b.Connect(Sine<double>(b, "xdot", 0.2, 2.0), e->get_xdot_input());
}

void Adaptive(DiagramBuilder& b, Logger& log) {
  auto* e = b.AddSystem<AdaptiveEstimator>("estimator", 0.02, IntentionEstimate{0.2, 0, 0, 0});
  ConnectEstimatorInputs(b, e);
  log.AddPort(e->get_estimate_output(), "estimate");
}

void Learning(DiagramBuilder& b, Logger& log) {
  auto* e =
      b.AddSystem<LearningEstimator>("estimator", 0.02, 0.25, IntentionEstimate{0.2, 0, 0, 0});
  ConnectEstimatorInputs(b, e);
  b.Connect(Sine<double>(b, "fp", 0.02, 3.0), e->get_filtered_force_input());
  log.AddPort(e->get_estimate_output(), "estimate");
}

void Rbf(DiagramBuilder& b, Logger& log) {
  auto* e = b.AddSystem<RbfEstimator>("estimator", 0.02, RbfNetwork::Recipe(),
                                      IntentionEstimate{0.2, 0, 0, 0});
  ConnectEstimatorInputs(b, e);
  log.AddPort(e->get_estimate_output(), "estimate");
}

void InnerLoop(DiagramBuilder& b, Logger& log) {
  auto* c = b.AddSystem<AdaptiveInnerLoop>("inner", std::make_shared<TwoLinkRegressor>(),
                                           TwoLinkGeometry{0.2, 0.2});
  const char* inputs[] = {"q_d", "qdot_d", "qddot_d", "q", "qdot", "F"};
  for (int i = 0; i < 6; ++i)
    b.Connect(
        Sine<Eigen::Vector2d>(b, std::string("src_") + inputs[i], 0.2 + 0.1 * i, 1.0 + 0.5 * i),
        c->GetInputPort<Eigen::Vector2d>(inputs[i]));
  log.AddPort(c->GetOutputPort<Eigen::Vector2d>("u"), "u");
}

class BumplessControl : public ::testing::TestWithParam<BumplessCase> {};

TEST_P(BumplessControl, OutputsContinuousAcrossAChange) { test::ExpectBumpless(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Blocks, BumplessControl,
    ::testing::Values(
        BumplessCase{"ImpedanceFilter_m_d", Filter, "filter.m_d", 3.0},
        BumplessCase{"ImpedanceFilter_c_d", Filter, "filter.c_d", 60.0},
        BumplessCase{"ImpedanceFilter_g_d", Filter, "filter.g_d", 200.0},
        BumplessCase{"ReferenceShaper_omega", Shaper, "shaper.omega", 40.0},
        BumplessCase{"FixedRestPosition_x_rest", Rest, "rest.x_rest", 0.3},
        BumplessCase{"MeasurementSampler_f_bias", Sampler, "sampler.f_bias", 2.0},
        BumplessCase{"JointVelocitySetpoint_gain", VelocitySetpoint, "setpoint.position_gain",
                     30.0},
        BumplessCase{"ComputedTorque_inertia", ComputedTorque, "current.inertia", 0.03},
        BumplessCase{"ComputedTorque_friction", ComputedTorque, "current.viscous_friction", 0.1},
        BumplessCase{"ComputedTorque_torque_per_ampere", ComputedTorque,
                     "current.torque_per_ampere", 0.5},
        BumplessCase{"ComputedTorque_kp", ComputedTorque, "current.kp", 1600.0},
        BumplessCase{"ComputedTorque_kd", ComputedTorque, "current.kd", 90.0},
        BumplessCase{"AdaptiveEstimator_gamma", Adaptive, "estimator.gamma", 0.06},
        BumplessCase{"LearningEstimator_gamma", Learning, "estimator.gamma", 0.06},
        BumplessCase{"RbfEstimator_gamma", Rbf, "estimator.gamma", 0.06},
        BumplessCase{"RbfEstimator_epsilon", Rbf, "estimator.epsilon", 0.01},
        BumplessCase{"AdaptiveInnerLoop_alpha", InnerLoop, "inner.alpha", 3.0},
        BumplessCase{"AdaptiveInnerLoop_K1", InnerLoop, "inner.K1", 10.0},
        BumplessCase{"AdaptiveInnerLoop_K2", InnerLoop, "inner.K2", 15.0},
        BumplessCase{"AdaptiveInnerLoop_Gamma1", InnerLoop, "inner.Gamma1", 5.0}),
    [](const ::testing::TestParamInfo<BumplessCase>& info) { return info.param.label; });

// The rule is not vacuous: a ramped parameter set at once (written straight into the Context
// between two ticks, bypassing the tuner) makes the output jump by the whole effect in one tick.
TEST(BumplessControl, AGainSetAtOnceWouldJump) {
  DiagramBuilder b("loop");
  Logger log(1e-3);
  VelocitySetpoint(b, log);
  auto diagram = b.Build();
  systems::SimulatorConfig config;
  config.integrator = systems::IntegratorKind::kRk4;
  config.settings.fixed_step = 2.5e-4;
  systems::Simulator sim(*diagram, config);
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(0.5).ok());
  const double before = log.at(log.num_rows() - 1, 1);
  sim.context().SetParameter(diagram->GetSubsystemByName("setpoint"), "position_gain", 30.0);
  ASSERT_TRUE(sim.AdvanceTo(0.501).ok());
  const double after = log.at(log.num_rows() - 1, 1);
  EXPECT_GT(std::abs(after - before), 0.1) << "the unramped change should step the setpoint";
}

}  // namespace
}  // namespace forcesync::control
