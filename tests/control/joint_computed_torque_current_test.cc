#include "control/joint_computed_torque_current.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "systems/framework/context.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/constant_source.h"
#include "systems/simulation/simulator.h"

namespace forcesync::control {
namespace {

JointComputedTorqueSettings Settings() {
  JointComputedTorqueSettings s;
  s.inertia = 0.02;
  s.viscous_friction = 0.05;
  s.torque_per_ampere = 1.2;
  s.kp = 400.0;
  s.kd = 40.0;
  return s;
}

TEST(JointComputedTorqueCurrentTest, IsComputedTorqueWithTheExternalTorqueCompensated) {
  const JointComputedTorqueCurrent law("setpoint", Settings());
  auto c = law.CreateDefaultContext();
  c->FixInputPort(law.get_position_reference_input(), 0.5);
  c->FixInputPort(law.get_velocity_reference_input(), 1.0);
  c->FixInputPort(law.get_acceleration_reference_input(), -2.0);
  c->FixInputPort(law.get_angle_input(), 0.45);
  c->FixInputPort(law.get_angular_velocity_input(), 0.8);
  c->FixInputPort(law.get_external_torque_input(), -0.3);
  c->EvalOutputs();
  const double v = -2.0 + 40.0 * (1.0 - 0.8) + 400.0 * (0.5 - 0.45);
  EXPECT_NEAR(c->GetOutput(law.get_setpoint_output()), (0.02 * v + 0.05 * 0.8 - 0.3) / 1.2, 1e-14);
}

// The rigid joint the law was designed for, in continuous time: J θ̈ + b θ̇ = K i − τ (the human
// applying −τ), with the law's current fed back directly. With a perfect model the error obeys
// ë + k_d ė + k_p e = 0 whatever the external torque.
class RigidJoint final : public systems::LeafSystem {
 public:
  RigidJoint(double J, double b, double K, double theta0)
      : LeafSystem("joint"), J_(J), b_(b), K_(K) {
    current_ = DeclareInputPort<double>("current");
    torque_ = DeclareInputPort<double>("external_torque");
    DeclareContinuousState(Eigen::Vector2d(theta0, 0.0), {"theta", "thetadot"});
    theta_ = DeclareOutputPort<double>(
        "theta", [this](const systems::Context& c, double* y) { *y = continuous_state(c)[0]; },
        systems::Feedthrough::None());
    rate_ = DeclareOutputPort<double>(
        "thetadot", [this](const systems::Context& c, double* y) { *y = continuous_state(c)[1]; },
        systems::Feedthrough::None());
  }
  void DoCalcTimeDerivatives(const systems::Context& c, std::span<double> d) const override {
    const auto x = continuous_state(c);
    d[0] = x[1];
    d[1] = (K_ * EvalInput(c, current_) - EvalInput(c, torque_) - b_ * x[1]) / J_;
  }
  systems::InputPort<double> current_, torque_;
  systems::OutputPort<double> theta_, rate_;

 private:
  double J_, b_, K_;
};

TEST(JointComputedTorqueCurrentTest, PerfectModelGivesTheDesignedErrorDynamics) {
  const JointComputedTorqueSettings s = Settings();  // k_p = 400, k_d = 40: ω = 20, ζ = 1
  systems::DiagramBuilder b("loop");
  auto* joint = b.AddSystem<RigidJoint>(s.inertia, s.viscous_friction, s.torque_per_ampere, 0.1);
  auto* law = b.AddSystem<JointComputedTorqueCurrent>("setpoint", s);
  auto* ref = b.AddSystem<primitives::ConstantSource<double>>("ref", 0.0);
  auto* zero = b.AddSystem<primitives::ConstantSource<double>>("zero", 0.0);
  auto* tau = b.AddSystem<primitives::ConstantSource<double>>("tau", 0.7);
  b.Connect(ref->get_output(), law->get_position_reference_input());
  b.Connect(zero->get_output(), law->get_velocity_reference_input());
  b.Connect(zero->get_output(), law->get_acceleration_reference_input());
  b.Connect(joint->theta_, law->get_angle_input());
  b.Connect(joint->rate_, law->get_angular_velocity_input());
  b.Connect(tau->get_output(), law->get_external_torque_input());
  b.Connect(tau->get_output(), joint->torque_);
  b.Connect(law->get_setpoint_output(), joint->current_);
  auto diagram = b.Build();
  systems::SimulatorConfig config;
  config.integrator = systems::IntegratorKind::kRk4;
  config.settings.fixed_step = 1e-5;
  systems::Simulator sim(*diagram, config);
  systems::Logger log(0.01);
  log.AddPort(joint->theta_, "theta");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(0.5).ok());
  // e = θ_r − θ = −θ: critically damped from e(0) = −0.1, ė(0) = 0: e = e0 (1 + ωt) e^{−ωt}.
  for (int r = 0; r < log.num_rows(); ++r) {
    const double t = log.at(r, 0), w = 20.0;
    EXPECT_NEAR(log.at(r, 1), 0.1 * (1 + w * t) * std::exp(-w * t), 1e-9) << "t = " << t;
  }
}

TEST(JointComputedTorqueCurrentTest, PortsParametersAndRefusals) {
  const JointComputedTorqueCurrent law("setpoint", Settings());
  ASSERT_EQ(law.num_input_ports(), 6);
  EXPECT_EQ(law.input_port(5).name(), "external_torque");
  EXPECT_EQ(law.output_port(0).name(), "current_setpoint");
  EXPECT_TRUE(law.output_port(0).feedthrough().time_invariant());
  auto c = law.CreateDefaultContext();
  EXPECT_EQ(c->GetParameter(law, "torque_per_ampere"), 1.2);
  EXPECT_THROW(c->SetParameter(law, "inertia", 0.0), systems::ParameterError);
  auto refuse = [](JointComputedTorqueSettings s) {
    try {
      JointComputedTorqueCurrent bad("setpoint", s);
    } catch (const systems::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  JointComputedTorqueSettings s = Settings();
  s.torque_per_ampere = 0.0;
  EXPECT_NE(refuse(s).find("JointComputedTorqueCurrent 'setpoint': torque_per_ampere [N m/A] = 0"),
            std::string::npos)
      << refuse(s);
  s = Settings();
  s.kd = -1.0;
  EXPECT_NE(refuse(s).find("kd [1/s] = -1"), std::string::npos) << refuse(s);
}

}  // namespace
}  // namespace forcesync::control
