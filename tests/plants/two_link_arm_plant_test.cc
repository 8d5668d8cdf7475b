#include "plants/two_link_arm_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "systems/framework/context.h"
#include "systems/framework/framework_error.h"
#include "systems/simulation/simulator.h"

namespace forcesync::plants {
namespace {

using systems::Context;

constexpr double kPi = std::numbers::pi;

TwoLinkArmPlantConfig WithBackend(ArmBackend backend) {
  TwoLinkArmPlantConfig config;
  config.backend = backend;
  return config;
}

TEST(TwoLinkArmPlantTest, DefaultsToSimbodyAtThePapersStartPose) {
  const TwoLinkArmPlant plant("arm");
  EXPECT_EQ(plant.backend(), ArmBackend::kSimbody);
  auto context = plant.CreateDefaultContext();
  const Eigen::Vector4d x = context->continuous_state();
  EXPECT_EQ(x, Eigen::Vector4d(-kPi / 3, 2 * kPi / 3, 0, 0));
  const Eigen::Vector2d X = context->GetOutput(plant.get_tip_position_output());
  EXPECT_NEAR(X[0], 0.2, 1e-15);
  EXPECT_NEAR(X[1], 0.0, 1e-15);
  EXPECT_EQ(context->GetOutput(plant.get_tip_velocity_output()), Eigen::Vector2d::Zero());
}

TEST(TwoLinkArmPlantTest, PortsHaveTheDocumentedNamesAndNoDirectFeedthrough) {
  const TwoLinkArmPlant plant("arm");
  ASSERT_EQ(plant.num_input_ports(), 2);
  EXPECT_EQ(plant.input_port(0).name(), "joint_torque");
  EXPECT_EQ(plant.input_port(1).name(), "tip_force");
  ASSERT_EQ(plant.num_output_ports(), 4);
  const std::vector<std::string> names = {"joint_state", "tip_position", "tip_velocity",
                                          "jacobian"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(plant.output_port(i).name(), names[i]);
    const systems::Feedthrough& f = plant.output_port(i).feedthrough();
    EXPECT_FALSE(f.all() || f.Reads(0) || f.Reads(1)) << names[i];
  }
  // Typed look-up by name agrees with the accessors.
  EXPECT_EQ(&plant.GetOutputPort<Eigen::Matrix2d>("jacobian").base(),
            &plant.get_jacobian_output().base());
  EXPECT_EQ(&plant.GetInputPort<Eigen::Vector2d>("tip_force").base(),
            &plant.get_tip_force_input().base());
  EXPECT_EQ(plant.continuous_state_names(),
            (std::vector<std::string>{"q1", "q2", "qdot1", "qdot2"}));
}

class TwoLinkArmPlantBackendTest : public ::testing::TestWithParam<ArmBackend> {};

TEST_P(TwoLinkArmPlantBackendTest, OutputsAndDerivativesAreTheModels) {
  const TwoLinkArmPlant plant("arm", WithBackend(GetParam()));
  const TwoLinkArmModel model;
  auto context = plant.CreateDefaultContext();
  const Eigen::Vector2d q(0.4, -1.2), qdot(0.7, -0.3), tau(0.2, -0.05), F(-2.6, 1.0);
  plant.SetJointState(*context, q, qdot);
  context->FixInputPort(plant.get_joint_torque_input(), tau);
  context->FixInputPort(plant.get_tip_force_input(), F);
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(plant.get_joint_state_output()),
            Eigen::Vector4d(q[0], q[1], qdot[0], qdot[1]));
  EXPECT_TRUE(context->GetOutput(plant.get_tip_position_output())
                  .isApprox(model.ForwardKinematics(q), 1e-14));
  EXPECT_TRUE(context->GetOutput(plant.get_tip_velocity_output())
                  .isApprox(model.TipVelocity(q, qdot), 1e-13));
  EXPECT_TRUE(context->GetOutput(plant.get_jacobian_output()).isApprox(model.Jacobian(q), 1e-13));
  Eigen::Vector4d derivatives;
  plant.DoCalcTimeDerivatives(*context, std::span<double>(derivatives.data(), 4));
  EXPECT_EQ(derivatives.head<2>(), qdot);
  EXPECT_TRUE(derivatives.tail<2>().isApprox(model.ForwardDynamics(q, qdot, tau, F), 1e-12));
}

// The closed-form backend keeps the sin/cos, X and Ẋ of a state in the context's cache: two
// contexts of one plant evaluated in turn, a write of the state between evaluations and a clone
// must each see the values of their own state.
TEST_P(TwoLinkArmPlantBackendTest, EachContextSeesTheValuesOfItsOwnState) {
  const TwoLinkArmPlant plant("arm", WithBackend(GetParam()));
  const TwoLinkArmModel model;
  auto a = plant.CreateDefaultContext();
  auto b = plant.CreateDefaultContext();
  const auto expect_model = [&](const systems::Context& c, const Eigen::Vector2d& q,
                                const Eigen::Vector2d& qdot) {
    EXPECT_TRUE(
        c.GetOutput(plant.get_tip_position_output()).isApprox(model.ForwardKinematics(q), 1e-14));
    EXPECT_TRUE(
        c.GetOutput(plant.get_tip_velocity_output()).isApprox(model.TipVelocity(q, qdot), 1e-13));
    EXPECT_TRUE(c.GetOutput(plant.get_jacobian_output()).isApprox(model.Jacobian(q), 1e-13));
  };
  for (auto* c : {a.get(), b.get()}) {
    c->FixInputPort(plant.get_joint_torque_input(), Eigen::Vector2d(0.2, -0.1));
    c->FixInputPort(plant.get_tip_force_input(), Eigen::Vector2d(-1.0, 0.5));
  }
  const Eigen::Vector2d qa(0.4, -1.2), va(0.7, -0.3), qb(-0.9, 2.0), vb(-0.2, 0.6);
  plant.SetJointState(*a, qa, va);
  plant.SetJointState(*b, qb, vb);
  a->EvalOutputs();
  b->EvalOutputs();
  expect_model(*a, qa, va);
  expect_model(*b, qb, vb);
  // Only q̇ changes: Ẋ must follow (the cache is of the whole state).
  const Eigen::Vector2d va2(-1.5, 0.25);
  a->mutable_continuous_state().tail<2>() = va2;
  a->EvalOutputs();
  expect_model(*a, qa, va2);
  Eigen::Vector4d derivatives;
  plant.DoCalcTimeDerivatives(*a, std::span<double>(derivatives.data(), 4));
  EXPECT_TRUE(derivatives.tail<2>().isApprox(
      model.ForwardDynamics(qa, va2, Eigen::Vector2d(0.2, -0.1), Eigen::Vector2d(-1.0, 0.5)),
      1e-12));
  const std::unique_ptr<systems::Context> copy = b->Clone();
  plant.SetJointState(*copy, qa, va);
  copy->EvalOutputs();
  expect_model(*copy, qa, va);
  b->EvalOutputs();
  expect_model(*b, qb, vb);
}

TEST_P(TwoLinkArmPlantBackendTest, FreeMotionConservesKineticEnergy) {
  TwoLinkArmPlantConfig config = WithBackend(GetParam());
  config.initial_qdot = Eigen::Vector2d(1.5, -2.0);
  const TwoLinkArmPlant plant("arm", config);
  auto context = plant.CreateDefaultContext();
  context->FixInputPort(plant.get_joint_torque_input(), Eigen::Vector2d::Zero());
  context->FixInputPort(plant.get_tip_force_input(), Eigen::Vector2d::Zero());
  systems::SimulatorConfig sim_config;
  sim_config.integrator = systems::IntegratorKind::kRk4;
  sim_config.settings.fixed_step = 1e-4;
  systems::Simulator simulator(plant, std::move(context), sim_config);
  const TwoLinkArmModel& model = plant.closed_form_model();
  const double e0 = model.KineticEnergy(config.initial_q, config.initial_qdot);
  const systems::SimulationStatus status = simulator.AdvanceTo(1.0);
  ASSERT_TRUE(status.ok()) << status.message;
  const Eigen::Vector4d x = simulator.context().continuous_state();
  EXPECT_NEAR(model.KineticEnergy(x.head<2>(), x.tail<2>()), e0, 1e-10 * e0);
  EXPECT_GT((x.head<2>() - config.initial_q).norm(), 0.5);  // it moved
}

INSTANTIATE_TEST_SUITE_P(Backends, TwoLinkArmPlantBackendTest,
                         ::testing::Values(ArmBackend::kSimbody, ArmBackend::kClosedForm),
                         [](const ::testing::TestParamInfo<ArmBackend>& info) {
                           return info.param == ArmBackend::kSimbody ? "Simbody" : "ClosedForm";
                         });

// Simulates `duration` seconds under constant inputs with fixed-step RK4 (h = 1e-4 s) and returns
// the tip position after every step (recorded by a monitor).
std::vector<Eigen::Vector2d> TipTrajectory(ArmBackend backend, const Eigen::Vector2d& tau,
                                           const Eigen::Vector2d& F, double duration) {
  TwoLinkArmPlantConfig config = WithBackend(backend);
  config.initial_qdot = Eigen::Vector2d(0.5, -0.25);
  const TwoLinkArmPlant plant("arm", config);
  auto context = plant.CreateDefaultContext();
  context->FixInputPort(plant.get_joint_torque_input(), tau);
  context->FixInputPort(plant.get_tip_force_input(), F);
  systems::SimulatorConfig sim_config;
  sim_config.integrator = systems::IntegratorKind::kRk4;
  sim_config.settings.fixed_step = 1e-4;
  systems::Simulator simulator(plant, std::move(context), sim_config);
  std::vector<Eigen::Vector2d> X;
  X.reserve(static_cast<size_t>(duration / sim_config.settings.fixed_step) + 10);
  simulator.AddMonitor([&](const Context& c) {
    X.push_back(c.GetOutput(plant.get_tip_position_output()));
    return systems::MonitorDecision::Continue();
  });
  const systems::SimulationStatus status = simulator.AdvanceTo(duration);
  EXPECT_TRUE(status.ok()) << status.message;
  return X;
}

double MaxDistance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  EXPECT_EQ(a.size(), b.size());
  double max = 0.0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    max = std::max(max, (a[i] - b[i]).norm());
  return max;
}

TEST(TwoLinkArmPlantTest, SimbodyAndClosedFormBackendsAgreeUnderConstantTorque) {
  const Eigen::Vector2d tau(0.05, -0.02);
  const Eigen::Vector2d no_force = Eigen::Vector2d::Zero();
  const auto simbody = TipTrajectory(ArmBackend::kSimbody, tau, no_force, 2.0);
  const auto closed = TipTrajectory(ArmBackend::kClosedForm, tau, no_force, 2.0);
  ASSERT_GE(simbody.size(), 20000u);
  const double max_difference = MaxDistance(simbody, closed);
  std::ostringstream text;
  text << std::scientific << max_difference;
  RecordProperty("max_tip_difference_m", text.str());
  EXPECT_LE(max_difference, 1e-9);
  // Not a trivial agreement: the tip travelled.
  EXPECT_GT((closed.back() - closed.front()).norm(), 0.05);
}

TEST(TwoLinkArmPlantTest, SimbodyAndClosedFormBackendsAgreeUnderATipForce) {
  const Eigen::Vector2d tau(0.01, 0.0);
  const Eigen::Vector2d F(-2.6, 0.5);
  const auto simbody = TipTrajectory(ArmBackend::kSimbody, tau, F, 2.0);
  const auto closed = TipTrajectory(ArmBackend::kClosedForm, tau, F, 2.0);
  EXPECT_LE(MaxDistance(simbody, closed), 1e-9);
}

TEST(TwoLinkArmPlantTest, TipForceMovesTheTipAlongTheForce) {
  // From rest, Ẍ = J M⁻¹ Jᵀ F (the inverse operational-space inertia, positive definite): the tip
  // starts moving with a positive component along F.
  const TwoLinkArmPlant plant("arm", WithBackend(ArmBackend::kClosedForm));
  auto context = plant.CreateDefaultContext();
  const Eigen::Vector2d F(-1.0, 0.0);
  context->FixInputPort(plant.get_tip_force_input(), F);
  context->FixInputPort(plant.get_joint_torque_input(), Eigen::Vector2d::Zero());
  context->EvalOutputs();
  Eigen::Vector4d d;
  plant.DoCalcTimeDerivatives(*context, std::span<double>(d.data(), 4));
  const Eigen::Vector2d Xddot = context->GetOutput(plant.get_jacobian_output()) * d.tail<2>();
  EXPECT_GT(Xddot.dot(F), 0.0);
}

TEST(TwoLinkArmPlantTest, RefusesBadConfiguration) {
  TwoLinkArmPlantConfig config;
  config.parameters.m2 = -1.0;
  try {
    TwoLinkArmPlant plant("arm", config);
    FAIL() << "accepted m2 = -1";
  } catch (const systems::ParameterError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("TwoLinkArmPlant 'arm'"), std::string::npos) << message;
    EXPECT_NE(message.find("m2 = -1"), std::string::npos) << message;
    EXPECT_NE(message.find("> 0 kg"), std::string::npos) << message;
  }
  TwoLinkArmPlantConfig bad_start;
  bad_start.initial_qdot[1] = std::numeric_limits<double>::quiet_NaN();
  try {
    TwoLinkArmPlant plant("arm", bad_start);
    FAIL() << "accepted a NaN initial rate";
  } catch (const systems::ParameterError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("initial_qdot"), std::string::npos) << message;
    EXPECT_NE(message.find("nan"), std::string::npos) << message;
  }
}

TEST(TwoLinkArmPlantTest, ParsesBackendNames) {
  EXPECT_EQ(ParseArmBackend("simbody"), ArmBackend::kSimbody);
  EXPECT_EQ(ParseArmBackend("closed-form"), ArmBackend::kClosedForm);
  EXPECT_EQ(ParseArmBackend(ToString(ArmBackend::kClosedForm)), ArmBackend::kClosedForm);
  try {
    ParseArmBackend("drake");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("allowed: simbody, closed-form"), std::string::npos);
  }
}

}  // namespace
}  // namespace forcesync::plants
