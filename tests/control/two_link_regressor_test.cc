#include "control/two_link_regressor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace forcesync::control {
namespace {

/// Physical parameters of a planar two-link arm (COM distances lc, inertias about the COM).
struct Arm {
  double m1, m2, l1, lc1, lc2, I1, I2;
  Eigen::Vector3d Upsilon() const {
    return {m1 * lc1 * lc1 + I1 + m2 * l1 * l1 + m2 * lc2 * lc2 + I2, m2 * l1 * lc2,
            m2 * lc2 * lc2 + I2};
  }
  /// M(q) from the Lagrangian, written from the link parameters (not from Υ).
  Eigen::Matrix2d M(const Eigen::Vector2d& q) const {
    const double c2 = std::cos(q[1]);
    Eigen::Matrix2d m;
    m(0, 0) = m1 * lc1 * lc1 + I1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I2;
    m(0, 1) = m(1, 0) = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2;
    m(1, 1) = m2 * lc2 * lc2 + I2;
    return m;
  }
  /// Christoffel-form C(q, q̇).
  Eigen::Matrix2d C(const Eigen::Vector2d& q, const Eigen::Vector2d& w) const {
    const double h = m2 * l1 * lc2 * std::sin(q[1]);
    Eigen::Matrix2d c;
    c << -h * w[1], -h * (w[0] + w[1]), h * w[0], 0.0;
    return c;
  }
};

// Y(q̈_r, q̇_r, q, q̇) Υ = M(q) q̈_r + C(q, q̇) q̇_r for the true Υ, at arbitrary arguments and for
// arm parameters other than the paper's.
TEST(TwoLinkRegressorTest, ReproducesTheArmDynamics) {
  const TwoLinkRegressor regressor;
  ASSERT_EQ(regressor.num_parameters(), 3);
  for (const Arm& arm :
       {Arm{2.0, 2.0, 0.2, 0.1, 0.1, 0.027, 0.027}, Arm{1.3, 0.7, 0.35, 0.12, 0.2, 0.04, 0.011}}) {
    const Eigen::Vector3d ups = arm.Upsilon();
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector2d a(std::sin(1.1 * trial), std::cos(0.7 * trial) * 3.0);
      const Eigen::Vector2d v(0.5 * std::cos(trial), -std::sin(2.3 * trial));
      const Eigen::Vector2d q(0.3 * trial - 2.0, 0.17 * trial - 1.5);
      const Eigen::Vector2d w(std::sin(0.4 * trial + 1), 2 * std::cos(0.9 * trial));
      Regressor::Matrix Y(2, 3);
      regressor.Compute(a, v, q, w, &Y);
      const Eigen::Vector2d expected = arm.M(q) * a + arm.C(q, w) * v;
      EXPECT_NEAR((Y * ups - expected).norm(), 0.0, 1e-14) << "trial " << trial;
    }
  }
  // The paper's arm: Υ = [0.174, 0.04, 0.047].
  const Eigen::Vector3d paper = Arm{2.0, 2.0, 0.2, 0.1, 0.1, 0.027, 0.027}.Upsilon();
  EXPECT_NEAR((paper - Eigen::Vector3d(0.174, 0.04, 0.047)).norm(), 0.0, 1e-15);
}

// With q̇_r = q̇ the Christoffel C makes Ṁ − 2C skew-symmetric: q̇ᵀ (Ṁ q̇ − 2 C q̇) = 0, where
// Ṁ = ∂M/∂q2 q̇2 is obtained from Y (the column terms multiplying cos q2).
TEST(TwoLinkRegressorTest, PassivityOfTheRegressorForm) {
  const TwoLinkRegressor regressor;
  const Arm arm{2.0, 2.0, 0.2, 0.1, 0.1, 0.027, 0.027};
  const Eigen::Vector2d q(0.4, 1.2), w(0.7, -1.1);
  const double h = 1e-6;
  const Eigen::Matrix2d Mdot = (arm.M(q + h * w) - arm.M(q - h * w)) / (2 * h);
  Regressor::Matrix Y(2, 3);
  regressor.Compute(Eigen::Vector2d::Zero(), w, q, w, &Y);  // = C(q, q̇) q̇
  EXPECT_NEAR(w.dot(Mdot * w - 2 * (Y * arm.Upsilon())), 0.0, 1e-9);
}

}  // namespace
}  // namespace forcesync::control
