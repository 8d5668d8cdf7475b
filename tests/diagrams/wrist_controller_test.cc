#include "diagrams/wrist_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <string>

#include "control/intention_estimate.h"
#include "systems/framework/context.h"
#include "systems/framework/event_executor.h"

namespace forcesync::diagrams {
namespace {

// A controller ticked by hand (it has no continuous state), as a real-time runner ticks it.
struct Ticked {
  std::unique_ptr<systems::Diagram> controller;
  std::unique_ptr<systems::Context> context;
  std::unique_ptr<systems::EventExecutor> executor;

  explicit Ticked(const WristConfig& config) : controller(BuildWristController(config)) {
    context = controller->CreateDefaultContext();
    executor = std::make_unique<systems::EventExecutor>(context.get());
  }
  // Feeds (τ, θ, θ̇), runs the tick at t and returns the named output.
  double Tick(double t, double tau, double theta, double rate, const char* output) {
    context->FixInputPort(controller->GetInputPort<double>(joint_ports::kExternalTorque), tau);
    context->FixInputPort(controller->GetInputPort<double>(joint_ports::kAngle), theta);
    context->FixInputPort(controller->GetInputPort<double>(joint_ports::kAngularVelocity), rate);
    EXPECT_TRUE(executor->Tick(t).ok);
    return context->GetOutput(controller->GetOutputPort<double>(output));
  }
};

TEST(WristControllerTest, TheBoundaryIsMeasurementsInAndTheDriveSetpointOut) {
  WristConfig config;
  config.loop.law = "impedance";
  const auto c = BuildWristController(config);
  ASSERT_EQ(c->num_input_ports(), 3);
  std::set<std::string> inputs;
  for (int i = 0; i < 3; ++i) inputs.insert(c->input_port(i).name());
  EXPECT_EQ(inputs, (std::set<std::string>{"external_torque", "angle", "angular_velocity"}));
  for (const char* name : {"external_torque", "angle", "angular_velocity"})
    EXPECT_NO_THROW(c->GetInputPort<double>(name));
  for (const char* name : {"drive_setpoint", "f_filtered", "x0", "x_d", "theta_r"})
    EXPECT_NO_THROW(c->GetOutputPort<double>(name)) << name;
  EXPECT_THROW(c->GetOutputPort<control::IntentionEstimate>("estimate"), systems::DiagramError);
  config.loop.law = "nn";
  const auto nn = BuildWristController(config);
  EXPECT_NO_THROW(nn->GetOutputPort<control::IntentionEstimate>("estimate"));
  EXPECT_EQ(nn->num_input_ports(), 3);
}

TEST(WristControllerTest, AtRestAtTheStartTheSetpointIsRest) {
  for (auto mode : {hardware::epos2::Epos2Mode::kPosition, hardware::epos2::Epos2Mode::kVelocity,
                    hardware::epos2::Epos2Mode::kCurrent}) {
    WristConfig config;
    config.loop.scenario = Scenario::kPeriodic;  // start at angle1 ≠ 0
    config.loop.law = "learning";
    config.drive_mode = mode;
    Ticked c(config);
    const double rest = mode == hardware::epos2::Epos2Mode::kPosition ? config.angle1 : 0.0;
    for (int k = 0; k < 50; ++k)
      EXPECT_NEAR(c.Tick(k * 1e-3, 0.0, config.angle1, 0.0, joint_ports::kDriveSetpoint), rest,
                  1e-15)
          << hardware::epos2::Epos2ModeKey(mode) << " tick " << k;
  }
}

// Impedance control under a constant torque τ: x_d = θ_start − τ' with M_d τ'' + C_d τ' = τ from
// rest, τ'(t) = (τ/C_d)(t − (M_d/C_d)(1 − e^{−C_d t/M_d})), sampled exactly (the filter is the
// exact zero-order-hold discretisation and τ is constant).
TEST(WristControllerTest, ImpedanceCommandIsTheFilteredTorqueInJointUnits) {
  WristConfig config;
  config.loop.law = "impedance";
  Ticked c(config);
  const double tau = -0.1, M = config.loop.m_d, C = config.loop.c_d;
  for (int k = 0; k <= 500; ++k) {
    const double t = k * 1e-3;
    const double x_d = c.Tick(t, tau, 0.0, 0.0, "x_d");
    const double filtered = tau / C * (t - M / C * (1.0 - std::exp(-C * t / M)));
    EXPECT_NEAR(x_d, 0.0 - filtered, 1e-12) << "t = " << t;
  }
}

// The adaptive law (18) at the joint held at θ = 0, θ̇ = 0 (so ĉ_h, k̂1, k̂2 do not move and
// x_δ = 0): x̂_h,k = θ_start − γ τ k dt, and x_d = x̂_h.
TEST(WristControllerTest, AdaptiveLawIntegratesTheTorqueWithItsGamma) {
  WristConfig config;
  config.loop.law = "adaptive";
  Ticked c(config);
  const double tau = -0.2;
  for (int k = 0; k <= 200; ++k) {
    const double x_d = c.Tick(k * 1e-3, tau, 0.0, 0.0, "x_d");
    EXPECT_NEAR(x_d, -config.loop.laws.Number("adaptive.gamma") * tau * k * 1e-3, 1e-13) << k;
  }
  const auto& e =
      c.context->GetOutput(c.controller->GetOutputPort<control::IntentionEstimate>("estimate"));
  EXPECT_NEAR(e.x_h_hat, -config.loop.laws.Number("adaptive.gamma") * tau * 0.2, 1e-13);
  EXPECT_EQ(e.c_h_hat, 0.0);
}

// The setpoint laws read the tick's samples: changing only the last tick's angle moves the
// velocity setpoint by −k_θ Δθ and the current setpoint by −Ĵ k_p Δθ / K̂_τ; the torque moves the
// current setpoint by Δτ / K̂_τ (the compensation of the human's torque).
TEST(WristControllerTest, VelocityAndCurrentSetpointsFollowTheTicksSamples) {
  const double d_theta = 1e-3, d_tau = 0.05;
  for (auto mode : {hardware::epos2::Epos2Mode::kVelocity, hardware::epos2::Epos2Mode::kCurrent}) {
    WristConfig config;
    config.loop.law = "impedance";
    config.drive_mode = mode;
    Ticked a(config), b(config), c(config);
    double sa = 0, sb = 0, sc = 0;
    for (int k = 0; k <= 20; ++k) {
      const bool last = k == 20;
      sa = a.Tick(k * 1e-3, -0.1, 0.0, 0.0, joint_ports::kDriveSetpoint);
      sb = b.Tick(k * 1e-3, -0.1, last ? d_theta : 0.0, 0.0, joint_ports::kDriveSetpoint);
      sc = c.Tick(k * 1e-3, last ? -0.1 + d_tau : -0.1, 0.0, 0.0, joint_ports::kDriveSetpoint);
    }
    if (mode == hardware::epos2::Epos2Mode::kVelocity) {
      EXPECT_NEAR(sb - sa, -config.velocity_position_gain * d_theta, 1e-12);
      EXPECT_NEAR(sc - sa, 0.0, 1e-15);  // the torque reaches θ̇_d only through the outer loop
    } else {
      const auto& m = config.computed_torque;
      EXPECT_NEAR(sb - sa, -m.inertia * m.kp * d_theta / m.torque_per_ampere, 1e-12);
      EXPECT_NEAR(sc - sa, d_tau / m.torque_per_ampere, 1e-12);
    }
  }
}

TEST(WristControllerTest, ABadConfigIsRefusedBeforeAnythingIsBuilt) {
  WristConfig config;
  config.loop.c_d = 0.0;
  try {
    BuildWristController(config);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("impedance.c_d = 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace forcesync::diagrams
