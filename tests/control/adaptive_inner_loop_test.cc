#include "control/adaptive_inner_loop.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "control/two_link_regressor.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant_source.h"
#include "systems/primitives/time_function_source.h"
#include "systems/simulation/simulator.h"

namespace forcesync::control {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kDt = 1e-3;

Eigen::Vector2d Fk(const Eigen::Vector2d& q) {
  return {0.2 * std::cos(q[0]) + 0.2 * std::cos(q[0] + q[1]),
          0.2 * std::sin(q[0]) + 0.2 * std::sin(q[0] + q[1])};
}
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
/// M̂, Ĉ of the two-link arm for a parameter vector Υ (docs/equations.md §4).
Eigen::Matrix2d M(const Eigen::Vector3d& u, const Eigen::Vector2d& q) {
  const double c2 = std::cos(q[1]);
  Eigen::Matrix2d m;
  m << u[0] + 2 * u[1] * c2, u[2] + u[1] * c2, u[2] + u[1] * c2, u[2];
  return m;
}
Eigen::Matrix2d C(const Eigen::Vector3d& u, const Eigen::Vector2d& q, const Eigen::Vector2d& w) {
  const double h = u[1] * std::sin(q[1]);
  Eigen::Matrix2d c;
  c << -h * w[1], -h * (w[0] + w[1]), h * w[0], 0.0;
  return c;
}
/// Y of docs/equations.md §4 written out.
Eigen::Matrix<double, 2, 3> Y(const Eigen::Vector2d& a, const Eigen::Vector2d& v,
                              const Eigen::Vector2d& q, const Eigen::Vector2d& w) {
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  Eigen::Matrix<double, 2, 3> y;
  y << a[0], 2 * c2 * a[0] + c2 * a[1] - s2 * w[1] * v[0] - s2 * (w[0] + w[1]) * v[1], a[1], 0.0,
      c2 * a[0] + s2 * w[0] * v[0], a[0] + a[1];
  return y;
}

struct Inputs {
  Eigen::Vector2d qd, wd, ad, q, w, F;
};

void Fix(systems::Context& c, const AdaptiveInnerLoop& loop, const Inputs& in) {
  c.FixInputPort(loop.get_q_desired_input(), in.qd);
  c.FixInputPort(loop.get_qdot_desired_input(), in.wd);
  c.FixInputPort(loop.get_qddot_desired_input(), in.ad);
  c.FixInputPort(loop.get_q_input(), in.q);
  c.FixInputPort(loop.get_qdot_input(), in.w);
  c.FixInputPort(loop.get_force_input(), in.F);
}

const Inputs kInputs{{-1.0, 2.1},   {0.1, -0.2},   {0.5, 0.3},
                     {-1.01, 2.08}, {0.12, -0.15}, {-2.5, 0.0}};

// u = Y Υ̂ + K r + Jᵀ F, i.e. M̂(q) q̈_r + Ĉ(q, q̇) q̇_r + K r + Jᵀ(q) F (6)-(8).
TEST(AdaptiveInnerLoopTest, TorqueMatchesEquation6) {
  const Eigen::Vector3d ups0(0.15, 0.03, 0.05);
  const double alpha = 1.5;
  const Eigen::Vector2d K(5.0, 7.5);
  AdaptiveInnerLoop loop("inner", std::make_shared<TwoLinkRegressor>(), {0.2, 0.2},
                         {.alpha = alpha, .K = K, .initial_upsilon = ups0});
  systems::Simulator sim(loop, loop.CreateDefaultContext());
  Fix(sim.context(), loop, kInputs);
  ASSERT_TRUE(sim.AdvanceTo(0.0).ok());
  sim.context().EvalOutputs();
  const Inputs& in = kInputs;
  const Eigen::Vector2d e = in.qd - in.q, ed = in.wd - in.w;
  const Eigen::Vector2d vr = in.wd + alpha * e, ar = in.ad + alpha * ed, r = ed + alpha * e;
  const Eigen::Vector2d u = M(ups0, in.q) * ar + C(ups0, in.q, in.w) * vr + K.cwiseProduct(r) +
                            NumericJacobian(in.q).transpose() * in.F;
  EXPECT_NEAR((sim.context().GetOutput(loop.get_torque_output()) - u).norm(), 0.0, 1e-9);
  EXPECT_NEAR((sim.context().GetOutput(loop.get_error_output()) - e).norm(), 0.0, 1e-16);
  EXPECT_EQ(sim.context().GetOutput(loop.get_parameter_estimate_output()), Eigen::VectorXd(ups0));
}

// Υ̂_{k+1} = Υ̂_k + dt Γ Yᵀ r (7), with the Context's Γ.
TEST(AdaptiveInnerLoopTest, ParameterUpdateIsForwardEulerOfEquation7) {
  AdaptiveInnerLoop loop("inner", std::make_shared<TwoLinkRegressor>(), {0.2, 0.2});
  auto context = loop.CreateDefaultContext();
  context->SetParameter(loop, "Gamma2", 2.0);
  systems::Simulator sim(loop, std::move(context));
  Fix(sim.context(), loop, kInputs);
  ASSERT_TRUE(sim.AdvanceTo(kDt).ok());  // ticks 0 and 1; the output shows Υ̂_1
  sim.context().EvalOutputs();
  const Inputs& in = kInputs;
  const Eigen::Vector2d e = in.qd - in.q, ed = in.wd - in.w;
  const Eigen::Vector2d vr = in.wd + e, ar = in.ad + ed, r = ed + e;
  const Eigen::Vector3d gamma(0.5, 2.0, 0.5);
  const Eigen::Vector3d expected = kDt * gamma.cwiseProduct(Y(ar, vr, in.q, in.w).transpose() * r);
  const Eigen::VectorXd ups1 = sim.context().GetOutput(loop.get_parameter_estimate_output());
  EXPECT_NEAR((ups1 - expected).norm(), 0.0, 1e-17);
  // Tick 1's torque uses Υ̂_1.
  const Eigen::Vector2d u = Y(ar, vr, in.q, in.w) * expected +
                            Eigen::Vector2d(5, 7.5).cwiseProduct(r) +
                            NumericJacobian(in.q).transpose() * in.F;
  EXPECT_NEAR((sim.context().GetOutput(loop.get_torque_output()) - u).norm(), 0.0, 1e-9);
}

// With perfect tracking and Υ̂ = 0 the torque is exactly the compensation Jᵀ(q) F, which cancels
// the human's push Jᵀ(q)(−F) on the plant (docs/equations.md §1 sign convention).
TEST(AdaptiveInnerLoopTest, CompensatesTheMeasuredForce) {
  AdaptiveInnerLoop loop("inner", std::make_shared<TwoLinkRegressor>(), {0.2, 0.2});
  AdaptiveInnerLoop off("off", std::make_shared<TwoLinkRegressor>(), {0.2, 0.2},
                        {.compensate_force = false});
  const Eigen::Vector2d q(-1.0471975511965976, 2.0943951023931953);
  const Inputs in{q, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                  q, Eigen::Vector2d::Zero(), Eigen::Vector2d(-2.576923, 0.0)};
  for (const AdaptiveInnerLoop* l : {&loop, &off}) {
    systems::Simulator sim(*l, l->CreateDefaultContext());
    Fix(sim.context(), *l, in);
    ASSERT_TRUE(sim.AdvanceTo(0.0).ok());
    sim.context().EvalOutputs();
    const Eigen::Vector2d u = sim.context().GetOutput(l->get_torque_output());
    const Eigen::Vector2d push = NumericJacobian(q).transpose() * (-in.F);
    if (l == &loop) {
      EXPECT_NEAR((u + push).norm(), 0.0, 1e-9);
    } else {
      EXPECT_EQ(u, Eigen::Vector2d::Zero());
    }
  }
}

// The torque is computed at the ticks and held in between, although q changes continuously.
TEST(AdaptiveInnerLoopTest, TorqueIsHeldBetweenTicks) {
  systems::DiagramBuilder b("loop");
  auto* q = b.AddSystem<primitives::TimeFunctionSource<Eigen::Vector2d>>(
      "q", [](double t) { return Eigen::Vector2d(-1.0 + 10 * t, 2.0); });
  auto* zero =
      b.AddSystem<primitives::ConstantSource<Eigen::Vector2d>>("zero", Eigen::Vector2d::Zero());
  auto* qd =
      b.AddSystem<primitives::ConstantSource<Eigen::Vector2d>>("qd", Eigen::Vector2d(-1.0, 2.0));
  auto* inner = b.AddSystem<AdaptiveInnerLoop>("inner", std::make_shared<TwoLinkRegressor>(),
                                               TwoLinkGeometry{0.2, 0.2});
  b.Connect(qd->get_output(), inner->get_q_desired_input());
  b.Connect(zero->get_output(), inner->get_qdot_desired_input());
  b.Connect(zero->get_output(), inner->get_qddot_desired_input());
  b.Connect(q->get_output(), inner->get_q_input());
  b.Connect(zero->get_output(), inner->get_qdot_input());
  b.Connect(zero->get_output(), inner->get_force_input());
  auto diagram = b.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(kDt / 4);
  log.AddPort(inner->get_torque_output(), "u");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(3 * kDt).ok());
  ASSERT_EQ(log.num_rows(), 13);
  for (int k = 0; k < 3; ++k) {
    // u_k = K r with r = α e = −10 t_k on joint 1.
    EXPECT_NEAR(log.at(4 * k, 1), 5.0 * (-10 * k * kDt), 1e-12) << "k = " << k;
    for (int j = 1; j < 4; ++j) EXPECT_EQ(log.at(4 * k + j, 1), log.at(4 * k, 1)) << k << "," << j;
  }
  EXPECT_NE(log.at(4, 1), log.at(0, 1));
}

TEST(AdaptiveInnerLoopTest, RefusesBadParameters) {
  auto message = [](auto make) {
    try {
      make();
    } catch (const systems::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  auto reg = std::make_shared<TwoLinkRegressor>();
  EXPECT_THAT(message([&] {
                AdaptiveInnerLoop("inner", reg, {0.2, 0.2}, {.alpha = 0.0});
              }),
              AllOf(HasSubstr("AdaptiveInnerLoop 'inner'"), HasSubstr("alpha"), HasSubstr("> 0")));
  EXPECT_THAT(message([&] {
                AdaptiveInnerLoop("inner", reg, {0.2, 0.2}, {.K = Eigen::Vector2d(5, -1)});
              }),
              AllOf(HasSubstr("K2"), HasSubstr("-1")));
  EXPECT_THAT(
      message([&] {
        AdaptiveInnerLoop("inner", reg, {0.2, 0.2}, {.Gamma = Eigen::Vector3d(0.5, -0.5, 0.5)});
      }),
      AllOf(HasSubstr("Gamma2"), HasSubstr("-0.5"), HasSubstr(">= 0")));
  EXPECT_THAT(message([&] {
                AdaptiveInnerLoop("inner", reg, {0.2, 0.2}, {.Gamma = Eigen::Vector2d(0.5, 0.5)});
              }),
              HasSubstr("Gamma has 2 entries"));
  EXPECT_THAT(message([&] {
                AdaptiveInnerLoop("inner", nullptr, {0.2, 0.2});
              }),
              HasSubstr("regressor is null"));
}

}  // namespace
}  // namespace forcesync::control
