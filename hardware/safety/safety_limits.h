#pragma once

#include <limits>
#include <string>
#include <vector>

#include "hardware/safety/iso_ts_15066.h"

namespace forcesync::hardware::safety {

/// What the drive is commanded in: the unit of the setpoint the supervisor checks.
enum class SetpointKind {
  kPosition,  ///< joint angle [rad]
  kVelocity,  ///< joint velocity [rad/s]
  kCurrent,   ///< motor current [A]
};
const char* SetpointKindName(SetpointKind kind);
/// The unit of a setpoint of `kind` ("rad", "rad/s", "A") and of its rate ("rad/s", "rad/s^2",
/// "A/s").
const char* SetpointUnit(SetpointKind kind);
const char* SetpointRateUnit(SetpointKind kind);

/// The limits the safety supervisor checks every tick, in joint-side SI units. A limit that must
/// be given by the integrator starts as "not set" (NaN) and Problems() refuses it until it is: a
/// rig's angles, speeds and currents have no safe default. Two have cited defaults: the contact
/// force (ISO/TS 15066, hands and fingers, quasi-static) and the consecutive deadline misses.
///
/// The joint torque limit is derived from the contact force unless given: a hand that touches the
/// link at distance r from the joint axis and pushes with force F loads the joint with τ = F r,
/// and for a measured τ the force on the hand is largest where r is smallest, so
/// external_torque = contact_force · contact_lever_arm with the SMALLEST distance from the axis at
/// which the hand can touch the link (its handle). The contact force is also checked on its own
/// against the magnitude of the force the sensor measures.
struct SafetyLimits {
  static constexpr double kNotSet = std::numeric_limits<double>::quiet_NaN();

  double angle_min_rad = kNotSet;   ///< lowest joint angle [rad]; < angle_max_rad
  double angle_max_rad = kNotSet;   ///< highest joint angle [rad]
  double velocity_rad_s = kNotSet;  ///< |θ̇| limit [rad/s] > 0
  /// The deceleration the joint brakes with after a quick stop [rad/s²] > 0 (the drive's quick
  /// stop deceleration 0x6085, joint side): with the angle limits it sets the braking distance.
  double braking_deceleration_rad_s2 = kNotSet;
  double current_a = kNotSet;  ///< |motor current| limit [A] > 0
  /// |F| limit on the force the sensor measures [N] > 0; default ISO/TS 15066's 140 N.
  double contact_force_n = iso_ts_15066::kHandsAndFingersQuasiStaticForceN;
  /// The smallest distance from the joint axis at which the hand can touch the link [m] > 0.
  double contact_lever_arm_m = kNotSet;
  /// |τ| limit [N m] > 0; not set = contact_force_n · contact_lever_arm_m (see above).
  double external_torque_nm = kNotSet;
  /// |Δ setpoint| per second [rad/s, rad/s² or A/s by the setpoint's kind] > 0.
  double setpoint_rate = kNotSet;
  /// Oldest force/torque sample the controller may use [s] > 0.
  double sensor_age_s = kNotSet;
  /// Oldest drive feedback (TPDO with position and velocity) the controller may use [s] > 0.
  double drive_feedback_age_s = 0.02;
  /// Consecutive missed deadlines that end the run, ≥ 1.
  int deadline_misses = 3;

  /// external_torque_nm if set, else contact_force_n · contact_lever_arm_m.
  double EffectiveExternalTorque() const;
};

/// Every violated rule, one sentence each naming the field (by the names `prefix` + field, e.g.
/// "limits.velocity"), its value and what is allowed; a limit not set is "missing". Empty if
/// valid.
std::vector<std::string> Problems(const SafetyLimits& limits, const std::string& prefix = "");

}  // namespace forcesync::hardware::safety
