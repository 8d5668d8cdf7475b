#include "control/integrated_inverse_kinematics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <utility>

#include "systems/simulation/simulator.h"

namespace forcesync::control {
namespace {

constexpr double kDt = 1e-3;

Eigen::Vector2d Fk(const Eigen::Vector2d& q) {
  return {0.2 * std::cos(q[0]) + 0.2 * std::cos(q[0] + q[1]),
          0.2 * std::sin(q[0]) + 0.2 * std::sin(q[0] + q[1])};
}

/// J = ∂φ/∂q by central differences (independent of the block's formula).
Eigen::Matrix2d NumericJacobian(const Eigen::Vector2d& q) {
  Eigen::Matrix2d J;
  const double h = 1e-6;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d dq = Eigen::Vector2d::Zero();
    dq[j] = h;
    J.col(j) = (Fk(q + dq) - Fk(q - dq)) / (2 * h);
  }
  return J;
}

struct Harness {
  IntegratedInverseKinematics ik;
  systems::Simulator sim;
  explicit Harness(const Eigen::Vector2d& q0, IntegratedInverseKinematicsOptions options = {})
      : ik("iik", {0.2, 0.2}, q0, options), sim(ik, ik.CreateDefaultContext()) {}
  void Fix(const Eigen::Vector2d& V, const Eigen::Vector2d& A, const Eigen::Vector2d& q,
           const Eigen::Vector2d& qdot) {
    sim.context().FixInputPort(ik.get_velocity_input(), V);
    sim.context().FixInputPort(ik.get_acceleration_input(), A);
    sim.context().FixInputPort(ik.get_q_input(), q);
    sim.context().FixInputPort(ik.get_qdot_input(), qdot);
  }
  Eigen::Vector2d Out(const systems::OutputPort<Eigen::Vector2d>& p) {
    sim.context().EvalOutputs();
    return sim.context().GetOutput(p);
  }
};

// q̇_d = J(q)⁻¹ Ẋ_r at the measured q, and q_d = q_d(0) + Σ dt q̇_d (forward Euler of ∫ J⁻¹ Ẋ dt).
TEST(IntegratedInverseKinematicsTest, IntegratesTheInverseJacobianTimesVelocity) {
  const Eigen::Vector2d q0(-1.0471975511965976, 2.0943951023931953), V(0.05, -0.02);
  Harness r(q0);
  r.Fix(V, Eigen::Vector2d::Zero(), q0, Eigen::Vector2d::Zero());
  ASSERT_TRUE(r.sim.AdvanceTo(0.0).ok());
  EXPECT_EQ(r.Out(r.ik.get_q_output()), q0);
  const Eigen::Vector2d qd = r.Out(r.ik.get_qdot_output());
  EXPECT_NEAR((NumericJacobian(q0) * qd - V).norm(), 0.0, 1e-9);
  ASSERT_TRUE(r.sim.AdvanceTo(10 * kDt).ok());
  EXPECT_NEAR((r.Out(r.ik.get_q_output()) - (q0 + 10 * kDt * qd)).norm(), 0.0, 1e-15);
  EXPECT_EQ(r.Out(r.ik.get_qddot_output()), Eigen::Vector2d::Zero());
}

// q̈_d = d/dt [J(q(t))⁻¹ Ẋ_r(t)] along a measured motion, checked by finite differences.
TEST(IntegratedInverseKinematicsTest, AccelerationIsTheDerivativeOfTheRate) {
  auto q_of = [](double t) { return Eigen::Vector2d(-1.0 + 0.3 * t, 2.0 - 0.5 * t * t); };
  auto w_of = [](double t) { return Eigen::Vector2d(0.3, -1.0 * t); };
  auto V_of = [](double t) { return Eigen::Vector2d(0.05 * std::cos(t), 0.02 * t); };
  auto A_of = [](double t) { return Eigen::Vector2d(-0.05 * std::sin(t), 0.02); };
  auto rate = [&](double t) {
    Harness r(q_of(t));
    r.Fix(V_of(t), A_of(t), q_of(t), w_of(t));
    EXPECT_TRUE(r.sim.AdvanceTo(0.0).ok());
    return std::make_pair(r.Out(r.ik.get_qdot_output()), r.Out(r.ik.get_qddot_output()));
  };
  const double h = 1e-5;
  for (double t : {0.1, 0.5, 0.9}) {
    const Eigen::Vector2d fd = (rate(t + h).first - rate(t - h).first) / (2 * h);
    EXPECT_NEAR((rate(t).second - fd).norm(), 0.0, 1e-6) << "t = " << t;
  }
}

TEST(IntegratedInverseKinematicsTest, SingularJacobianThrowsOrHolds) {
  const Eigen::Vector2d q0(0.3, 1.0), q_singular(0.3, 0.0);
  {
    Harness r(q0);
    r.Fix({0.01, 0.0}, Eigen::Vector2d::Zero(), q_singular, Eigen::Vector2d::Zero());
    const systems::SimulationStatus status = r.sim.AdvanceTo(0.0);
    EXPECT_EQ(status.outcome, systems::SimulationStatus::Outcome::kBlockError);
    EXPECT_THAT(status.message,
                ::testing::AllOf(::testing::HasSubstr("IntegratedInverseKinematics 'iik'"),
                                 ::testing::HasSubstr("singular")));
  }
  Harness r(q0, {.singular = OutOfReachPolicy::kHoldLast});
  r.Fix({0.01, 0.0}, Eigen::Vector2d::Zero(), q_singular, Eigen::Vector2d::Zero());
  ASSERT_TRUE(r.sim.AdvanceTo(3 * kDt).ok());
  EXPECT_EQ(r.Out(r.ik.get_q_output()), q0);
  EXPECT_EQ(r.Out(r.ik.get_qdot_output()), Eigen::Vector2d::Zero());
  r.sim.context().EvalOutputs();
  EXPECT_EQ(r.sim.context().GetOutput(r.ik.get_singular_ticks_output()), 4.0);
}

TEST(IntegratedInverseKinematicsTest, RefusesBadParameters) {
  EXPECT_THROW(IntegratedInverseKinematics("iik", {0.0, 0.2}, Eigen::Vector2d::Zero()),
               systems::ParameterError);
  EXPECT_THROW(IntegratedInverseKinematics("iik", {0.2, 0.2}, Eigen::Vector2d(NAN, 0)),
               systems::ParameterError);
}

}  // namespace
}  // namespace forcesync::control
