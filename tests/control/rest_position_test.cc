#include "control/rest_position.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace forcesync::control {
namespace {

struct Outputs {
  double x0, x_d;
  Eigen::Vector2d X_d;
};

Outputs Evaluate(const RestPosition& rp, double fp, const IntentionEstimate& e, double f, double x,
                 double xdot) {
  auto c = rp.CreateDefaultContext();
  c->FixInputPort(rp.get_filtered_force_input(), fp);
  c->FixInputPort(rp.get_estimate_input(), e);
  c->FixInputPort(rp.get_force_input(), f);
  c->FixInputPort(rp.get_x_input(), x);
  c->FixInputPort(rp.get_xdot_input(), xdot);
  c->EvalOutputs();
  return {c->GetOutput(rp.get_rest_position_output()), c->GetOutput(rp.get_command_output()),
          c->GetOutput(rp.get_planar_command_output())};
}

// (15)-(16) for chosen numbers: x0 = f' + x̂_h − ĉ_h ẋ + k̂1 sgn(x f) x + k̂2 sgn(ẋ f) ẋ, x_d = x0 −
// f'.
TEST(RestPositionTest, ComputesEquations15And16) {
  RestPosition rp("rest");
  const IntentionEstimate e{0.24, 0.02, -0.04, 0.01};
  // f < 0, x > 0, ẋ > 0: sgn(x f) = sgn(ẋ f) = −1.
  Outputs o = Evaluate(rp, 0.003, e, -1.5, 0.21, 0.05);
  const double x0 = 0.003 + 0.24 - 0.02 * 0.05 + (-0.04) * (-1) * 0.21 + 0.01 * (-1) * 0.05;
  EXPECT_NEAR(o.x0, x0, 1e-16);
  EXPECT_NEAR(o.x_d, x0 - 0.003, 1e-16);
  EXPECT_EQ(o.X_d[0], o.x_d);
  EXPECT_EQ(o.X_d[1], 0.0);
  // f > 0, ẋ < 0: sgn(x f) = +1, sgn(ẋ f) = −1.
  o = Evaluate(rp, -0.01, e, 2.0, 0.3, -0.1);
  EXPECT_NEAR(o.x0, -0.01 + 0.24 + 0.02 * 0.1 - 0.04 * 0.3 + 0.01 * 0.1, 1e-16);
  // f = 0: sgn(0) = 0, x_δ vanishes.
  o = Evaluate(rp, 0.0, e, 0.0, 0.3, -0.1);
  EXPECT_NEAR(o.x0, 0.24 + 0.02 * 0.1, 1e-16);
}

// With the estimator laws f' cancels in x_d = x0 − f' (recipe §4 stage 3).
TEST(RestPositionTest, FilteredForceCancelsInTheCommand) {
  RestPosition rp("rest");
  const IntentionEstimate e{0.25, 0.0, 0.0, 0.0};
  EXPECT_NEAR(Evaluate(rp, 0.02, e, -1, 0.2, 0).x_d, 0.25, 1e-16);
  EXPECT_NEAR(Evaluate(rp, -0.05, e, -1, 0.2, 0).x_d, 0.25, 1e-16);
}

TEST(RestPositionTest, PlanarCommandOnTheYAxis) {
  RestPosition rp("rest", 1, 0.35);
  const Outputs o = Evaluate(rp, 0.0, {0.1, 0, 0, 0}, 1.0, 0.0, 0.0);
  EXPECT_EQ(o.X_d, Eigen::Vector2d(0.35, 0.1));
}

TEST(RestPositionTest, RefusesBadParameters) {
  try {
    RestPosition("rest", 2);
    FAIL();
  } catch (const systems::ParameterError& e) {
    EXPECT_THAT(e.what(),
                ::testing::AllOf(::testing::HasSubstr("RestPosition 'rest'"),
                                 ::testing::HasSubstr("axis"), ::testing::HasSubstr("2")));
  }
  EXPECT_THROW(RestPosition("rest", 0, INFINITY), systems::ParameterError);
}

}  // namespace
}  // namespace forcesync::control
