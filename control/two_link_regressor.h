#pragma once

#include "control/regressor.h"

namespace forcesync::control {

/// The regressor of the planar two-link arm in a horizontal plane (no gravity), docs/equations.md §4,
/// rows = joints, columns = Υ1..Υ3:
///
///     Y = [ q̈r1,  2c2 q̈r1 + c2 q̈r2 − s2 q̇2 q̇r1 − s2 (q̇1 + q̇2) q̇r2,  q̈r2      ;
///           0,    c2 q̈r1 + s2 q̇1 q̇r1,                                q̈r1 + q̈r2 ]
///
/// with c2, s2 of the measured q2, so that Y Υ = M(q) q̈_r + C(q, q̇) q̇_r with the Slotine–Li
/// (Christoffel) C and Υ = [m1 lc1² + I1 + m2 l1² + m2 lc2² + I2, m2 l1 lc2, m2 lc2² + I2]
/// ([0.174, 0.04, 0.047] for the paper's arm). Parameter-free.
class TwoLinkRegressor final : public Regressor {
 public:
  int num_parameters() const override { return 3; }
  void Compute(const Eigen::Vector2d& qddot_r, const Eigen::Vector2d& qdot_r,
               const Eigen::Vector2d& q, const Eigen::Vector2d& qdot, Matrix* Y) const override;
};

}  // namespace forcesync::control
