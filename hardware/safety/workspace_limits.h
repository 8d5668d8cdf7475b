#pragma once

#include <limits>
#include <string>
#include <vector>

#include "hardware/safety/iso_ts_15066.h"

namespace forcesync::hardware::safety {

/// The task-space limits of an arm's safety supervisor (ArmSafetySupervisor), beyond each joint's
/// SafetyLimits: the region the hand may move in, the contact force at the hand and the shared
/// force/torque sensor's age, and the consecutive deadline misses of the one control loop. SI
/// units in the arm's base frame. The region has no safe default (it is the rig's): it starts as
/// "not set" (NaN) and Problems() refuses it until it is given.
///
/// The region is the rectangle [x_min, x_max] × [y_min, y_max] [m] of the plane the hand moves in
/// (the arm of Section 5.1 is planar); the hand is the point the forward kinematics give, where
/// the sensor and the handle are.
struct WorkspaceLimits {
  static constexpr double kNotSet = std::numeric_limits<double>::quiet_NaN();

  double x_min_m = kNotSet;  ///< < x_max_m
  double x_max_m = kNotSet;
  double y_min_m = kNotSet;  ///< < y_max_m
  double y_max_m = kNotSet;
  /// |F| limit on the force the sensor at the hand measures [N] > 0; default ISO/TS 15066's
  /// quasi-static figure for hands and fingers, 140 N (the wrist's too).
  double contact_force_n = iso_ts_15066::kHandsAndFingersQuasiStaticForceN;
  /// Oldest force/torque sample the controller may use [s] > 0.
  double sensor_age_s = kNotSet;
  /// Consecutive missed deadlines that end the run, ≥ 1.
  int deadline_misses = 3;

  /// Whether (x, y) [m] is inside the region (its edges included).
  bool Contains(double x_m, double y_m) const {
    return x_m >= x_min_m && x_m <= x_max_m && y_m >= y_min_m && y_m <= y_max_m;
  }
};

/// Every violated rule of `limits`, one sentence each naming the field (`prefix` + field, e.g.
/// "workspace.x_min"), its value and what is allowed; a region edge not set is "missing".
std::vector<std::string> Problems(const WorkspaceLimits& limits, const std::string& prefix = "");
/// The same with the region's fields named by `prefix` ("workspace.") and the others
/// (contact_force, sensor_age, deadline_misses) by `interaction_prefix` ("limits.").
std::vector<std::string> Problems(const WorkspaceLimits& limits, const std::string& prefix,
                                  const std::string& interaction_prefix);

}  // namespace forcesync::hardware::safety
