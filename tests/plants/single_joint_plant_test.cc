#include "plants/single_joint_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "systems/framework/context.h"
#include "systems/framework/framework_error.h"
#include "systems/simulation/simulator.h"

namespace forcesync::plants {
namespace {

// Integrates `plant` from its default state under constant torques to each time in `times` and
// returns (θ, θ̇) there. Fixed-step RK4, h = 1e-4 s.
std::vector<Eigen::Vector2d> StepResponse(const SingleJointPlant& plant, double motor,
                                          double external, const std::vector<double>& times,
                                          double J_override = 0.0) {
  auto context = plant.CreateDefaultContext();
  context->FixInputPort(plant.get_motor_torque_input(), motor);
  context->FixInputPort(plant.get_external_torque_input(), external);
  if (J_override > 0) context->SetParameter(plant, "J", J_override);
  systems::SimulatorConfig config;
  config.integrator = systems::IntegratorKind::kRk4;
  config.settings.fixed_step = 1e-4;
  systems::Simulator simulator(plant, std::move(context), config);
  std::vector<Eigen::Vector2d> samples;
  for (double t : times) {
    const systems::SimulationStatus status = simulator.AdvanceTo(t);
    EXPECT_TRUE(status.ok()) << status.message;
    simulator.context().EvalOutputs();
    samples.emplace_back(simulator.context().GetOutput(plant.get_angle_output()),
                         simulator.context().GetOutput(plant.get_angular_velocity_output()));
  }
  return samples;
}

TEST(SingleJointPlantTest, DampedStepResponseIsTheClosedForm) {
  // From rest under a constant net torque τ: θ̇ = (τ/b)(1 − e^{−t/T}), θ = (τ/b)(t − T(1 −
  // e^{−t/T})), T = J/b.
  constexpr double J = 0.02, b = 0.1, motor = 0.3, external = -0.1;
  const SingleJointPlant plant("wrist", J, b);
  const std::vector<double> times = {0.05, 0.2, 0.5, 1.0, 3.0};
  const auto samples = StepResponse(plant, motor, external, times);
  const double tau = motor + external, T = J / b;
  for (size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    const double decay = 1.0 - std::exp(-t / T);
    EXPECT_NEAR(samples[i][0], tau / b * (t - T * decay), 1e-10) << "t = " << t;
    EXPECT_NEAR(samples[i][1], tau / b * decay, 1e-10) << "t = " << t;
  }
}

TEST(SingleJointPlantTest, UndampedStepResponseIsAParabola) {
  constexpr double J = 0.05, motor = 0.2;
  const SingleJointPlant plant("wrist", J, 0.0, 0.3, -0.1);
  const std::vector<double> times = {0.5, 2.0};
  const auto samples = StepResponse(plant, motor, 0.0, times);
  for (size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    EXPECT_NEAR(samples[i][0], 0.3 - 0.1 * t + motor * t * t / (2 * J), 1e-11);
    EXPECT_NEAR(samples[i][1], -0.1 + motor * t / J, 1e-11);
  }
}

TEST(SingleJointPlantTest, InertiaIsAContextParameter) {
  const SingleJointPlant plant("wrist", 0.05, 0.0);
  const auto samples = StepResponse(plant, 0.2, 0.0, {1.0}, /*J_override=*/0.1);
  EXPECT_NEAR(samples[0][1], 0.2 * 1.0 / 0.1, 1e-11);
  auto context = plant.CreateDefaultContext();
  EXPECT_THROW(context->SetParameter(plant, "J", 0.0), systems::ParameterError);
  EXPECT_THROW(context->SetParameter(plant, "b", -1.0), systems::ParameterError);
  EXPECT_NO_THROW(context->SetParameter(plant, "b", 0.0));
}

TEST(SingleJointPlantTest, PortsAndInitialState) {
  const SingleJointPlant plant("wrist", 0.01, 0.02, 0.4, -0.5);
  ASSERT_EQ(plant.num_input_ports(), 2);
  EXPECT_EQ(plant.input_port(0).name(), "motor_torque");
  EXPECT_EQ(plant.input_port(1).name(), "external_torque");
  ASSERT_EQ(plant.num_output_ports(), 2);
  EXPECT_EQ(plant.output_port(0).name(), "angle");
  EXPECT_EQ(plant.output_port(1).name(), "angular_velocity");
  for (int i = 0; i < 2; ++i) {
    const systems::Feedthrough& f = plant.output_port(i).feedthrough();
    EXPECT_FALSE(f.all() || f.Reads(0) || f.Reads(1));
  }
  auto context = plant.CreateDefaultContext();
  EXPECT_EQ(context->GetOutput(plant.get_angle_output()), 0.4);
  EXPECT_EQ(context->GetOutput(plant.get_angular_velocity_output()), -0.5);
  EXPECT_EQ(context->GetParameter(plant, "J"), 0.01);
  EXPECT_EQ(context->GetParameter(plant, "b"), 0.02);
}

std::string RefusalMessage(double J, double b, double angle = 0.0) {
  try {
    SingleJointPlant plant("wrist", J, b, angle);
  } catch (const systems::ParameterError& e) {
    return e.what();
  }
  return "";
}

TEST(SingleJointPlantTest, RefusesBadParametersNamingThem) {
  const std::string zero_J = RefusalMessage(0.0, 0.1);
  EXPECT_NE(zero_J.find("SingleJointPlant 'wrist': inertia J [kg m^2] = 0"), std::string::npos)
      << zero_J;
  EXPECT_NE(zero_J.find("> 0"), std::string::npos) << zero_J;
  const std::string negative_b = RefusalMessage(0.01, -0.5);
  EXPECT_NE(negative_b.find("viscous friction b [N m s/rad] = -0.5"), std::string::npos)
      << negative_b;
  EXPECT_NE(negative_b.find(">= 0"), std::string::npos) << negative_b;
  EXPECT_FALSE(RefusalMessage(std::numeric_limits<double>::quiet_NaN(), 0.1).empty());
  const std::string bad_angle = RefusalMessage(0.01, 0.1, std::numeric_limits<double>::infinity());
  EXPECT_NE(bad_angle.find("initial_angle [rad] = inf"), std::string::npos) << bad_angle;
}

}  // namespace
}  // namespace forcesync::plants
