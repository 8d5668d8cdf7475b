#pragma once

#include <Eigen/Core>

namespace forcesync::control {

/// The linear-in-the-parameters form of a 2-joint arm's dynamics used by the adaptive inner loop
/// (6)-(7): M(q) q̈_r + C(q, q̇) q̇_r + G(q) = Y(q̈_r, q̇_r, q, q̇) Υ for the unknown parameters Υ
/// (num_parameters() of them, at most kMaxParameters). One virtual call per controller tick
/// computes the whole 2 × P matrix (fixed maximum size: no allocation).
class Regressor {
 public:
  static constexpr int kMaxParameters = 16;
  /// 2 × P, P = num_parameters(); storage fixed at 2 × kMaxParameters.
  using Matrix = Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::ColMajor, 2, kMaxParameters>;

  virtual ~Regressor() = default;
  /// P, constant over the object's life, in [1, kMaxParameters].
  virtual int num_parameters() const = 0;
  /// Writes Y (already sized 2 × P by the caller) for the reference acceleration q̈_r [rad/s²],
  /// reference velocity q̇_r [rad/s], the measured q [rad] and q̇ [rad/s]. Must not allocate.
  virtual void Compute(const Eigen::Vector2d& qddot_r, const Eigen::Vector2d& qdot_r,
                       const Eigen::Vector2d& q, const Eigen::Vector2d& qdot, Matrix* Y) const = 0;
};

}  // namespace forcesync::control
