#pragma once

#include <string>

namespace forcesync::control {

/// Which closed-form inverse-kinematics solution of the planar two-link arm to take: the sign of
/// the elbow angle q2 (the paper's start pose q = (−π/3, 2π/3) is kPositive).
enum class ElbowBranch { kPositive, kNegative };

/// What an inverse-kinematics block does when its target cannot be solved at a tick (out of reach,
/// or so close to the workspace boundary that J is singular).
enum class OutOfReachPolicy {
  /// Throw std::domain_error from the tick's update, naming the block, the time, the target and
  /// the reachable range. The Simulator ends the run there with SimulationStatus::kBlockError and
  /// that message (what was logged is kept).
  kThrow,
  /// Keep outputting the last valid solution (q_d held, q̇_d = q̈_d = 0) and count the tick in the
  /// "unreachable_ticks" output, which a monitor can watch. The first tick must be solvable.
  kHoldLast,
};

/// Link lengths of the controller's planar two-link model [m], checked finite and > 0 in the
/// blocks' constructors (the controller's own model of the robot, not the plant: control does not
/// depend on plants).
struct TwoLinkGeometry {
  double l1 = 0.2;
  double l2 = 0.2;
};

namespace internal {
/// Throws systems::ParameterError unless both lengths are finite and > 0.
void CheckGeometry(const std::string& who, const TwoLinkGeometry& g);
}  // namespace internal

}  // namespace forcesync::control
