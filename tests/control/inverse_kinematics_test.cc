#include "control/inverse_kinematics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "systems/simulation/simulator.h"

namespace forcesync::control {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kL1 = 0.2, kL2 = 0.2;
constexpr double kDt = 1e-3;

Eigen::Vector2d Fk(const Eigen::Vector2d& q, double l1 = kL1, double l2 = kL2) {
  return {l1 * std::cos(q[0]) + l2 * std::cos(q[0] + q[1]),
          l1 * std::sin(q[0]) + l2 * std::sin(q[0] + q[1])};
}

double WrapAngle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

TEST(InverseKinematicsTest, InverseOfForwardKinematicsIsTheIdentity) {
  InverseKinematics ik("ik", {kL1, kL2});
  InverseKinematics ik_neg("ik_neg", {0.3, 0.2}, {.elbow = ElbowBranch::kNegative});
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  for (double q1 : {-2.5, -std::numbers::pi / 3, 0.0, 0.7, 2.9}) {
    for (double q2 : {0.05, 1.0, 2 * std::numbers::pi / 3, 3.0}) {
      Eigen::Vector2d q, qd, qdd;
      ASSERT_TRUE(ik.Solve(Fk({q1, q2}), zero, zero, &q, &qd, &qdd));
      EXPECT_NEAR(WrapAngle(q[0] - q1), 0.0, 1e-9) << q1 << ", " << q2;
      EXPECT_NEAR(q[1], q2, 1e-9) << q1 << ", " << q2;
      EXPECT_EQ(qd, zero);
      EXPECT_EQ(qdd, zero);
      ASSERT_TRUE(ik_neg.Solve(Fk({q1, -q2}, 0.3, 0.2), zero, zero, &q, &qd, &qdd));
      EXPECT_NEAR(WrapAngle(q[0] - q1), 0.0, 1e-9);
      EXPECT_NEAR(q[1], -q2, 1e-9);
    }
  }
  // The paper's start: X = (0.2, 0) ↔ q = (−π/3, 2π/3).
  Eigen::Vector2d q, qd, qdd;
  ASSERT_TRUE(ik.Solve({0.2, 0.0}, zero, zero, &q, &qd, &qdd));
  EXPECT_NEAR(q[0], -std::numbers::pi / 3, 1e-12);
  EXPECT_NEAR(q[1], 2 * std::numbers::pi / 3, 1e-12);
}

// Along a joint trajectory q(t): feed X(t) = φ(q(t)) and its derivatives by central finite
// differences of X (not through J); q̇_d, q̈_d must be the analytic q̇(t), q̈(t).
TEST(InverseKinematicsTest, RatesMatchFiniteDifferencesOfTheTrajectory) {
  InverseKinematics ik("ik", {kL1, kL2});
  auto q_of = [](double t) {
    return Eigen::Vector2d(-1.0 + 0.3 * std::sin(t), 2.0 + 0.2 * std::cos(2 * t));
  };
  const double h = 1e-4;
  for (double t : {0.0, 0.4, 1.3, 2.2}) {
    const Eigen::Vector2d X = Fk(q_of(t));
    const Eigen::Vector2d V = (Fk(q_of(t + h)) - Fk(q_of(t - h))) / (2 * h);
    const Eigen::Vector2d A = (Fk(q_of(t + h)) - 2 * X + Fk(q_of(t - h))) / (h * h);
    Eigen::Vector2d q, qd, qdd;
    ASSERT_TRUE(ik.Solve(X, V, A, &q, &qd, &qdd));
    const Eigen::Vector2d qd_true(0.3 * std::cos(t), -0.4 * std::sin(2 * t));
    const Eigen::Vector2d qdd_true(-0.3 * std::sin(t), -0.8 * std::cos(2 * t));
    EXPECT_NEAR((q - q_of(t)).norm(), 0.0, 1e-12) << "t = " << t;
    EXPECT_NEAR((qd - qd_true).norm(), 0.0, 1e-7) << "t = " << t;
    EXPECT_NEAR((qdd - qdd_true).norm(), 0.0, 1e-4) << "t = " << t;
  }
}

TEST(InverseKinematicsTest, BlockSolvesAtTicksAndHoldsTheSolution) {
  InverseKinematics ik("ik", {kL1, kL2});
  auto context = ik.CreateDefaultContext();
  const Eigen::Vector2d X = Fk({-0.9, 1.9}), V(0.01, -0.02), A(0.1, 0.0);
  context->FixInputPort(ik.get_position_input(), X);
  context->FixInputPort(ik.get_velocity_input(), V);
  context->FixInputPort(ik.get_acceleration_input(), A);
  systems::Simulator sim(ik, std::move(context));
  ASSERT_TRUE(sim.AdvanceTo(0.0).ok());
  sim.context().EvalOutputs();
  Eigen::Vector2d q, qd, qdd;
  ASSERT_TRUE(ik.Solve(X, V, A, &q, &qd, &qdd));
  EXPECT_EQ(sim.context().GetOutput(ik.get_q_output()), q);
  EXPECT_EQ(sim.context().GetOutput(ik.get_qdot_output()), qd);
  EXPECT_EQ(sim.context().GetOutput(ik.get_qddot_output()), qdd);
  EXPECT_EQ(sim.context().GetOutput(ik.get_unreachable_ticks_output()), 0.0);
}

TEST(InverseKinematicsTest, OutOfReachTargetThrowsNamingBlockTimeAndTarget) {
  InverseKinematics ik("ik", {kL1, kL2});
  auto context = ik.CreateDefaultContext();
  context->FixInputPort(ik.get_position_input(), Eigen::Vector2d(0.2, 0.0));
  context->FixInputPort(ik.get_velocity_input(), Eigen::Vector2d::Zero());
  context->FixInputPort(ik.get_acceleration_input(), Eigen::Vector2d::Zero());
  systems::Simulator sim(ik, std::move(context));
  ASSERT_TRUE(sim.AdvanceTo(5 * kDt).ok());
  sim.context().FixInputPort(ik.get_position_input(), Eigen::Vector2d(0.45, 0.0));
  const systems::SimulationStatus status = sim.AdvanceTo(10 * kDt);
  EXPECT_EQ(status.outcome, systems::SimulationStatus::Outcome::kBlockError);
  EXPECT_THAT(status.message,
              AllOf(HasSubstr("InverseKinematics 'ik'"), HasSubstr("t = 0.006"), HasSubstr("0.45"),
                    HasSubstr("out of reach"), HasSubstr("0.4 m")));
  // The outputs still show the last solution (no NaN).
  sim.context().EvalOutputs();
  EXPECT_TRUE(sim.context().GetOutput(ik.get_q_output()).allFinite());
  // Solve() reports it without writing.
  EXPECT_FALSE(ik.Solve(Eigen::Vector2d(0.45, 0.0), Eigen::Vector2d::Zero(),
                        Eigen::Vector2d::Zero(), nullptr, nullptr, nullptr));
}

TEST(InverseKinematicsTest, HoldLastPolicyHoldsAndCounts) {
  InverseKinematics ik("ik", {kL1, kL2}, {.out_of_reach = OutOfReachPolicy::kHoldLast});
  auto context = ik.CreateDefaultContext();
  const Eigen::Vector2d X0(0.2, 0.0);
  context->FixInputPort(ik.get_position_input(), X0);
  context->FixInputPort(ik.get_velocity_input(), Eigen::Vector2d(0.1, 0.0));
  context->FixInputPort(ik.get_acceleration_input(), Eigen::Vector2d::Zero());
  systems::Simulator sim(ik, std::move(context));
  ASSERT_TRUE(sim.AdvanceTo(2 * kDt).ok());
  sim.context().EvalOutputs();
  const Eigen::Vector2d q_ok = sim.context().GetOutput(ik.get_q_output());
  // Beyond reach: |X| = 0.5 m > l1 + l2.
  sim.context().FixInputPort(ik.get_position_input(), Eigen::Vector2d(0.0, 0.5));
  ASSERT_TRUE(sim.AdvanceTo(5 * kDt).ok());
  sim.context().EvalOutputs();
  EXPECT_EQ(sim.context().GetOutput(ik.get_q_output()), q_ok);
  EXPECT_EQ(sim.context().GetOutput(ik.get_qdot_output()), Eigen::Vector2d::Zero());
  EXPECT_EQ(sim.context().GetOutput(ik.get_unreachable_ticks_output()), 3.0);
  EXPECT_TRUE(sim.context().GetOutput(ik.get_q_output()).allFinite());
}

TEST(InverseKinematicsTest, RefusesBadParameters) {
  try {
    InverseKinematics("ik", {0.2, -0.1});
    FAIL();
  } catch (const systems::ParameterError& e) {
    EXPECT_THAT(e.what(),
                AllOf(HasSubstr("InverseKinematics 'ik'"), HasSubstr("l2"), HasSubstr("-0.1")));
  }
  EXPECT_THROW(InverseKinematics("ik", {0.2, 0.2}, {.period = 0.0}), systems::ParameterError);
  EXPECT_THROW(InverseKinematics("ik", {0.2, 0.2}, {.min_abs_sin_q2 = 1.0}),
               systems::ParameterError);
}

}  // namespace
}  // namespace forcesync::control
