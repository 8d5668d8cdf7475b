#include "hardware/safety/safety_limits.h"

#include <cmath>
#include <cstdio>

#include "hardware/safety/limit_problems.h"

namespace forcesync::hardware::safety {

const char* SetpointKindName(SetpointKind kind) {
  switch (kind) {
    case SetpointKind::kPosition:
      return "position";
    case SetpointKind::kVelocity:
      return "velocity";
    case SetpointKind::kCurrent:
      return "current";
  }
  return "?";
}

const char* SetpointUnit(SetpointKind kind) {
  switch (kind) {
    case SetpointKind::kPosition:
      return "rad";
    case SetpointKind::kVelocity:
      return "rad/s";
    case SetpointKind::kCurrent:
      return "A";
  }
  return "?";
}

const char* SetpointRateUnit(SetpointKind kind) {
  switch (kind) {
    case SetpointKind::kPosition:
      return "rad/s";
    case SetpointKind::kVelocity:
      return "rad/s^2";
    case SetpointKind::kCurrent:
      return "A/s";
  }
  return "?";
}

double SafetyLimits::EffectiveExternalTorque() const {
  if (!std::isnan(external_torque_nm)) return external_torque_nm;
  return contact_force_n * contact_lever_arm_m;
}

std::vector<std::string> Problems(const SafetyLimits& l, const std::string& prefix) {
  std::vector<std::string> out;
  const std::string p = prefix;
  auto finite_angle = [&](const char* name, double v) {
    if (std::isnan(v))
      out.push_back(p + name + " is missing: the supervisor needs the joint's angle limits [rad]");
    else if (!std::isfinite(v))
      out.push_back(p + name + " = " + LimitText(v) + " is not allowed: it must be finite [rad]");
  };
  finite_angle("angle_min", l.angle_min_rad);
  finite_angle("angle_max", l.angle_max_rad);
  if (std::isfinite(l.angle_min_rad) && std::isfinite(l.angle_max_rad) &&
      !(l.angle_min_rad < l.angle_max_rad))
    out.push_back(p + "angle_min = " + LimitText(l.angle_min_rad) + " rad is not below " + p +
                  "angle_max = " + LimitText(l.angle_max_rad) + " rad; it must be");
  AddPositiveLimitProblem(&out, p + "velocity", l.velocity_rad_s, "rad/s");
  AddPositiveLimitProblem(&out, p + "braking_deceleration", l.braking_deceleration_rad_s2,
                          "rad/s^2");
  AddPositiveLimitProblem(&out, p + "current", l.current_a, "A");
  AddPositiveLimitProblem(&out, p + "contact_force", l.contact_force_n, "N");
  AddPositiveLimitProblem(&out, p + "contact_lever_arm", l.contact_lever_arm_m, "m");
  if (!std::isnan(l.external_torque_nm))
    AddPositiveLimitProblem(&out, p + "external_torque", l.external_torque_nm, "N m");
  AddPositiveLimitProblem(&out, p + "setpoint_rate", l.setpoint_rate, "setpoint unit per second");
  AddPositiveLimitProblem(&out, p + "sensor_age", l.sensor_age_s, "s");
  AddPositiveLimitProblem(&out, p + "drive_feedback_age", l.drive_feedback_age_s, "s");
  AddAtLeastOneProblem(&out, p + "deadline_misses", l.deadline_misses);
  return out;
}

}  // namespace forcesync::hardware::safety
