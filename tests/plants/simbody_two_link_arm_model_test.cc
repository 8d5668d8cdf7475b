#include "plants/simbody_two_link_arm_model.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <numbers>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "plants/two_link_arm_model.h"
#include "plants/two_link_arm_plant.h"
#include "systems/framework/context.h"
#include "tests/support/counting_allocator.h"

// Heap allocations are counted by tests/support/counting_allocator, switched on for the whole
// executable: the tests below read differences of the counter.
namespace {
using forcesync::test::g_allocations;
const bool g_counting_on = (forcesync::test::g_counting = true);
}  // namespace

namespace forcesync::plants {
namespace {

constexpr double kPi = std::numbers::pi;
const Eigen::Vector2d kStartPose(-kPi / 3.0, 2.0 * kPi / 3.0);

// |a − b| ≤ tolerance · |b|, element-wise norms, with an absolute floor for values near zero.
template <typename A, typename B>
::testing::AssertionResult RelativelyClose(const A& a, const B& b, double tolerance) {
  const double error = (a - b).norm();
  const double bound = tolerance * std::max(b.norm(), 1e-3);
  if (error <= bound) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "|a - b| = " << error << " > " << bound
                                       << "\n a = " << a.transpose() << "\n b = " << b.transpose();
}

class SimbodyTwoLinkArmModelTest : public ::testing::TestWithParam<TwoLinkArmParameters> {
 protected:
  Eigen::Vector2d Random(double range) {
    std::uniform_real_distribution<double> d(-range, range);
    return {d(rng_), d(rng_)};
  }
  std::mt19937 rng_{77};
};

TEST_P(SimbodyTwoLinkArmModelTest, AgreesWithTheClosedFormAtRandomStates) {
  const TwoLinkArmModel closed(GetParam());
  const SimbodyTwoLinkArmModel simbody(GetParam());
  constexpr double kTolerance = 1e-12;
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Vector2d q = Random(kPi);
    const Eigen::Vector2d qdot = Random(5.0);
    const Eigen::Vector2d tau = Random(3.0);
    const Eigen::Vector2d F = Random(20.0);
    SCOPED_TRACE(::testing::Message()
                 << "q = " << q.transpose() << ", qdot = " << qdot.transpose());
    EXPECT_TRUE(RelativelyClose(simbody.ForwardDynamics(q, qdot, tau, F),
                                closed.ForwardDynamics(q, qdot, tau, F), kTolerance));
    EXPECT_TRUE(
        RelativelyClose(simbody.ForwardKinematics(q), closed.ForwardKinematics(q), kTolerance));
    EXPECT_TRUE(
        RelativelyClose(simbody.TipVelocity(q, qdot), closed.TipVelocity(q, qdot), kTolerance));
    EXPECT_TRUE(
        RelativelyClose(simbody.Jacobian(q).reshaped(), closed.Jacobian(q).reshaped(), kTolerance));
    EXPECT_TRUE(RelativelyClose(simbody.JacobianDotTimesQdot(q, qdot),
                                closed.JacobianDotTimesQdot(q, qdot), kTolerance));
  }
}

TEST_P(SimbodyTwoLinkArmModelTest, EachLoadAloneAgreesWithTheClosedForm) {
  // Separates the torque, tip-force and velocity paths, so a sign error in one cannot hide.
  const TwoLinkArmModel closed(GetParam());
  const SimbodyTwoLinkArmModel simbody(GetParam());
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector2d q = Random(kPi);
    const Eigen::Vector2d v = Random(5.0);
    EXPECT_TRUE(RelativelyClose(simbody.ForwardDynamics(q, zero, v, zero),
                                closed.ForwardDynamics(q, zero, v, zero), 1e-12));
    EXPECT_TRUE(RelativelyClose(simbody.ForwardDynamics(q, zero, zero, v),
                                closed.ForwardDynamics(q, zero, zero, v), 1e-12));
    EXPECT_TRUE(RelativelyClose(simbody.ForwardDynamics(q, v, zero, zero),
                                closed.ForwardDynamics(q, v, zero, zero), 1e-12));
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, SimbodyTwoLinkArmModelTest,
                         ::testing::Values(TwoLinkArmParameters{},
                                           TwoLinkArmParameters{.m1 = 1.5,
                                                                .m2 = 0.7,
                                                                .l1 = 0.3,
                                                                .l2 = 0.25,
                                                                .lc1 = 0.12,
                                                                .lc2 = 0.2,
                                                                .I1 = 0.01,
                                                                .I2 = 0.02},
                                           TwoLinkArmParameters{.m1 = 3.0,
                                                                .m2 = 1.0,
                                                                .l1 = 0.5,
                                                                .l2 = 0.1,
                                                                .lc1 = 0.5,
                                                                .lc2 = 0.03,
                                                                .I1 = 0.2,
                                                                .I2 = 0.001}));

TEST(SimbodyTwoLinkArmModelBasicsTest, StartPosePutsTheTipAtThePapersStart) {
  const SimbodyTwoLinkArmModel arm;
  const Eigen::Vector2d X = arm.ForwardKinematics(kStartPose);
  EXPECT_NEAR(X[0], 0.2, 1e-15);
  EXPECT_NEAR(X[1], 0.0, 1e-15);
}

TEST(SimbodyTwoLinkArmModelBasicsTest, ConstructorValidatesParameters) {
  TwoLinkArmParameters p;
  p.lc1 = 0.3;
  EXPECT_THROW(SimbodyTwoLinkArmModel{p}, std::invalid_argument);
}

TEST(SimbodyTwoLinkArmModelBasicsTest, CopiesAndMovesAreIndependentModels) {
  TwoLinkArmParameters p;
  p.m2 = 1.0;
  const SimbodyTwoLinkArmModel original(p);
  SimbodyTwoLinkArmModel copy(original);
  EXPECT_EQ(copy.parameters().m2, 1.0);
  const Eigen::Vector2d q(0.1, 0.2), qdot(1, 2), tau(0.3, -0.1), F(1, 0);
  EXPECT_EQ(copy.ForwardDynamics(q, qdot, tau, F), original.ForwardDynamics(q, qdot, tau, F));
  SimbodyTwoLinkArmModel assigned;
  assigned = copy;
  EXPECT_EQ(assigned.ForwardDynamics(q, qdot, tau, F), original.ForwardDynamics(q, qdot, tau, F));
  SimbodyTwoLinkArmModel moved(std::move(copy));
  EXPECT_EQ(moved.ForwardDynamics(q, qdot, tau, F), original.ForwardDynamics(q, qdot, tau, F));
}

TEST(SimbodyTwoLinkArmModelBasicsTest, RepeatedQueriesAtOneStateAgree) {
  const SimbodyTwoLinkArmModel arm;
  const Eigen::Vector2d q(0.4, -1.0), qdot(0.5, 0.25);
  const Eigen::Vector2d first = arm.ForwardDynamics(q, qdot, {0.1, 0.2}, {0.0, 1.0});
  const Eigen::Vector2d X = arm.ForwardKinematics(q);
  EXPECT_EQ(arm.ForwardDynamics(q, qdot, {0.1, 0.2}, {0.0, 1.0}), first);
  EXPECT_EQ(arm.ForwardKinematics(q), X);
  // Loads are inputs of the call, not state: a different load changes the answer.
  EXPECT_NE(arm.ForwardDynamics(q, qdot, {0.0, 0.0}, {0.0, 0.0}), first);
}

// Operator new calls per call of `query(q, qdot, tau, F)`, over `calls` calls at changing states
// after one warm-up call.
template <typename Query>
double AllocationsPerCall(Query query, int calls = 1000) {
  Eigen::Vector2d q(0.1, 0.2), qdot(0.3, -0.4), tau(0.5, 0.1), F(1.0, -2.0);
  volatile double sink = query(q, qdot, tau, F);
  const long before = g_allocations.load();
  for (int i = 0; i < calls; ++i) {
    q += Eigen::Vector2d(1e-3, -2e-3);
    qdot += Eigen::Vector2d(1e-2, 1e-2);
    sink = sink + query(q, qdot, tau, F);
  }
  return static_cast<double>(g_allocations.load() - before) / calls;
}

using V = const Eigen::Vector2d&;

template <typename Model>
double ForwardDynamicsAllocations(const Model& arm) {
  return AllocationsPerCall([&](V q, V v, V t, V f) { return arm.ForwardDynamics(q, v, t, f)[0]; });
}

template <typename Model>
void ExpectKinematicsDoNotAllocate(const Model& arm) {
  EXPECT_EQ(AllocationsPerCall([&](V q, V, V, V) { return arm.ForwardKinematics(q)[0]; }), 0);
  EXPECT_EQ(AllocationsPerCall([&](V q, V v, V, V) { return arm.TipVelocity(q, v)[0]; }), 0);
  EXPECT_EQ(AllocationsPerCall([&](V q, V, V, V) { return arm.Jacobian(q)(0, 1); }), 0);
  EXPECT_EQ(AllocationsPerCall([&](V q, V v, V, V) { return arm.JacobianDotTimesQdot(q, v)[0]; }),
            0);
}

TEST(SimbodyTwoLinkArmModelAllocationTest, CounterSeesAllocations) {
  const long before = g_allocations.load();
  void* volatile p = ::operator new(16);
  ::operator delete(p);
  EXPECT_EQ(g_allocations.load() - before, 1);
}

TEST(SimbodyTwoLinkArmModelAllocationTest, ClosedFormDoesNotAllocate) {
  const TwoLinkArmModel arm;
  EXPECT_EQ(ForwardDynamicsAllocations(arm), 0);
  ExpectKinematicsDoNotAllocate(arm);
}

TEST(SimbodyTwoLinkArmModelAllocationTest, SimbodyKinematicsDoNotAllocate) {
  ExpectKinematicsDoNotAllocate(SimbodyTwoLinkArmModel());
}

TEST(SimbodyTwoLinkArmModelAllocationTest, SimbodyForwardDynamicsAllocatesOnlyInsideSimbody) {
  // Simbody 3.7's forward-dynamics operators create temporary SimTK::Vector handles inside the
  // compiled library (16 operator-new calls per call on the path used); this pins that number so
  // that any allocation added on our side shows.
  const double allocations = ForwardDynamicsAllocations(SimbodyTwoLinkArmModel());
  ::testing::Test::RecordProperty("allocations_per_forward_dynamics", std::to_string(allocations));
  EXPECT_LE(allocations, 16);
}

// Heap allocations per right-hand-side evaluation of a TwoLinkArmPlant (all outputs, then the
// derivatives), as the simulator does it.
double PlantEvaluationAllocations(ArmBackend backend) {
  TwoLinkArmPlantConfig config;
  config.backend = backend;
  const TwoLinkArmPlant plant("arm", config);
  auto context = plant.CreateDefaultContext();
  context->FixInputPort(plant.get_joint_torque_input(), Eigen::Vector2d(0.1, -0.2));
  context->FixInputPort(plant.get_tip_force_input(), Eigen::Vector2d(-2.6, 0.0));
  Eigen::Vector4d derivatives;
  const std::span<double> out(derivatives.data(), 4);
  constexpr int kCalls = 1000;
  context->EvalOutputs();
  plant.DoCalcTimeDerivatives(*context, out);
  const long before = g_allocations.load();
  for (int i = 0; i < kCalls; ++i) {
    context->mutable_continuous_state()[0] += 1e-4;
    context->mutable_continuous_state()[3] += 1e-3;
    context->EvalContinuousOutputs();
    plant.DoCalcTimeDerivatives(*context, out);
  }
  return static_cast<double>(g_allocations.load() - before) / kCalls;
}

TEST(SimbodyTwoLinkArmModelAllocationTest, PlantEvaluationAllocatesOnlyInsideSimbody) {
  EXPECT_EQ(PlantEvaluationAllocations(ArmBackend::kClosedForm), 0);
  EXPECT_LE(PlantEvaluationAllocations(ArmBackend::kSimbody), 16);
}

}  // namespace
}  // namespace forcesync::plants
