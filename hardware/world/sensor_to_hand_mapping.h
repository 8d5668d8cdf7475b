#pragma once

#include <array>
#include <string>
#include <vector>

#include "hardware/netft/netft_calibration.h"
#include "hardware/world/sensor_to_joint_mapping.h"

namespace forcesync::hardware::world {

/// Where the force/torque sensor sits at a planar arm's hand, and which way round it measures:
/// what turns the force F it measures in its own frame into the task-space interaction force of
/// the arm's controller (the paper's f along the base frame's x, and the hand force in the base
/// frame for the supervisor), issue 17.
///
/// The sensor's `in_plane` axes (two of x, y, z: the first, then the second, as a right-handed
/// pair about the arm's joint axes) span the plane the arm moves in; the first is at
/// `mounting_angle` [rad] from the last link (from the elbow to the hand, counter-clockwise
/// about the joint axes). With the joint angles q1, q2 the sensor's first axis is at
/// φ = q1 + q2 + mounting_angle in the base frame, so the force on the sensor is, in the base
/// frame,
///
///   F_base = R(φ) [F_a, F_b],   R(φ) = [[cos φ, −sin φ], [sin φ, cos φ]],
///
/// and the interaction force with the paper's sign (f < 0 when the hand lags the intention:
/// f is the force the robot applies to the human along x, the human applies −f) is
///
///   f = sign · e_x · F_base.
///
/// `sign` = −1 when the sensor measures the force the human applies to its tool side (the
/// handle on the tool side, ATI's convention: the load applied to the tool plate), +1 when it is
/// mounted the other way round. A task force along the base frame's y (the arm's paper
/// experiments push along x only) is F_base's second component, for the supervisor's |F|.
struct SensorToHandMapping {
  std::array<SensorAxis, 2> in_plane = {SensorAxis::kX, SensorAxis::kY};
  double mounting_angle_rad = 0.0;
  double sign = -1.0;
};

/// Every violated rule (names prefixed by `prefix`, e.g. "sensor_to_hand."): two equal in-plane
/// axes, a non-finite mounting angle, a sign other than ±1. Empty if valid.
std::vector<std::string> Problems(const SensorToHandMapping& mapping,
                                  const std::string& prefix = "");

/// F_base of the formula above [N]: the force on the sensor in the arm's base frame.
std::array<double, 2> HandForceInBaseFrame(const SensorToHandMapping& mapping, double q1_rad,
                                           double q2_rad, const netft::NetFtWrench& wrench);
/// f of the formula above [N], the paper's sign.
double InteractionForceAlongX(const SensorToHandMapping& mapping, double q1_rad, double q2_rad,
                              const netft::NetFtWrench& wrench);

}  // namespace forcesync::hardware::world
