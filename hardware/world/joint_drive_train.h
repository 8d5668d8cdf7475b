#pragma once

#include <string>
#include <vector>

namespace forcesync::hardware::world {

/// The drive train of a joint driven in current mode (an arm's joint, issue 17): what turns the
/// joint torque the controller's inner loop commands (6) into the motor current the EPOS2 is
/// given, and the measured current back into joint torque:
///
///   τ = η N k_t i,   i = τ / (η N k_t),
///
/// with N the gear ratio (motor turns per joint turn) > 0, η the gearhead's efficiency in (0, 1]
/// and k_t the motor's torque constant [N m/A] > 0 (maxon's datasheet values). One efficiency both
/// ways: a gearhead back-driven by the hand passes less torque than this, so the current the
/// inner loop asks for is the least that gives its torque while motoring — the controller's
/// model, as K̂_τ is the wrist's (control::JointComputedTorqueSettings). `sign` = ±1 turns the
/// motor's positive direction into the joint's.
struct JointDriveTrain {
  double gear_ratio = 1.0;
  double efficiency = 1.0;
  double torque_constant_nm_per_a = 1.0;
  double sign = 1.0;

  /// η N k_t [N m/A], the joint torque per ampere.
  double TorquePerAmpere() const { return efficiency * gear_ratio * torque_constant_nm_per_a; }
  /// i [A] for the joint torque τ [N m].
  double MotorCurrent(double joint_torque_nm) const {
    return sign * joint_torque_nm / TorquePerAmpere();
  }
  /// τ [N m] for the motor current i [A].
  double JointTorque(double motor_current_a) const {
    return sign * motor_current_a * TorquePerAmpere();
  }
};

/// Every violated rule (names prefixed by `prefix`, e.g. "joint1."); empty if valid.
std::vector<std::string> Problems(const JointDriveTrain& train, const std::string& prefix = "");

}  // namespace forcesync::hardware::world
