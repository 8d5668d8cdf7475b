#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace forcesync::hardware::world {

/// The forward kinematics of a planar two-link arm with revolute joints (the paper's (1) and (2)):
/// what the robot's side needs of the arm to give its controller the hand's position and velocity
/// from the drives' joint angles, and the safety supervisor the hand's place in the workspace.
///
///   X = φ(q) = [l1 cos q1 + l2 cos(q1 + q2), l1 sin q1 + l2 sin(q1 + q2)]   (1)
///   Ẋ = J(q) q̇                                                             (2)
///
/// q1 from the base's x axis, q2 from link 1, both counter-clockwise [rad]; X in the base frame
/// [m]. Parameters: the link lengths l1, l2 [m] > 0 and finite (the controller's arm.l1, arm.l2:
/// the same model its inverse kinematics uses). The simulated plant's full model is
/// plants::TwoLinkArmModel; hardware/ does not depend on plants/ (tests compare the two).
struct TwoLinkKinematics {
  double l1_m = 0.2;
  double l2_m = 0.2;

  /// X = φ(q) [m].
  Eigen::Vector2d Tip(const Eigen::Vector2d& q) const;
  /// Ẋ = J(q) q̇ [m/s].
  Eigen::Vector2d TipVelocity(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot) const;
};

/// Every violated rule (names prefixed by `prefix`, e.g. "arm."): a length not finite and > 0.
std::vector<std::string> Problems(const TwoLinkKinematics& kinematics,
                                  const std::string& prefix = "");

}  // namespace forcesync::hardware::world
