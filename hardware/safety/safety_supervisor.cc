#include "hardware/safety/safety_supervisor.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace forcesync::hardware::safety {

SafetySupervisor::SafetySupervisor(const SafetyLimits& limits, SetpointKind kind, double period_s)
    : limits_(limits), kind_(kind), period_(period_s) {
  std::vector<std::string> problems = Problems(limits, "limits.");
  if (!(std::isfinite(period_s) && period_s > 0))
    problems.push_back("the tick period = " + std::to_string(period_s) +
                       " s is not allowed: it must be finite and > 0");
  if (!problems.empty()) {
    std::string text = "SafetySupervisor:";
    for (const std::string& p : problems) text += "\n  " + p;
    throw std::invalid_argument(text);
  }
  torque_limit_ = limits_.EffectiveExternalTorque();
}

double SafetySupervisor::BrakingDistance(double velocity_rad_s, double feedback_age_s) const {
  const double v = std::abs(velocity_rad_s);
  return v * (period_ + std::max(0.0, feedback_age_s)) +
         v * v / (2.0 * limits_.braking_deceleration_rad_s2);
}

bool SafetySupervisor::Breach(const SafetySample& s, SafetyFaultCause cause, double value,
                              double limit, const char* format, ...) {
  va_list args;
  va_start(args, format);
  RecordFault(&fault_, cause, s.tick, s.time_s, value, limit, format, args);
  va_end(args);
  return false;
}

void SafetySupervisor::Trip(SafetyFaultCause cause, long tick, double time_s, const char* text,
                            double value, double limit) {
  if (tripped()) return;
  fault_.cause = cause;
  fault_.tick = tick;
  fault_.time_s = time_s;
  fault_.value = value;
  fault_.limit = limit;
  std::snprintf(fault_.message, sizeof fault_.message, "%s", text);
}

void SafetySupervisor::Reset(double setpoint) {
  fault_ = SafetyFault{};
  last_setpoint_ = setpoint;
  ++resets_;
}

bool SafetySupervisor::Check(const SafetySample& s) {
  if (tripped()) return false;
  ++checks_;
  const SafetyLimits& l = limits_;

  // 1. Every value finite.
  const NamedValue values[] = {{"the command (drive setpoint)", s.setpoint},
                               {"the joint angle", s.angle_rad},
                               {"the joint velocity", s.velocity_rad_s},
                               {"the motor current", s.current_a},
                               {"the external torque", s.external_torque_nm},
                               {"the contact force", s.contact_force_n},
                               {"the sensor's age", s.sensor_age_s},
                               {"the drive feedback's age", s.drive_feedback_age_s}};
  if (const NamedValue* v = FirstNonFinite(values))
    return Breach(s, SafetyFaultCause::kNonFinite, v->value, 0.0, "%s is %s at t = %.4f s", v->name,
                  std::isnan(v->value) ? "NaN" : "infinite", s.time_s);

  // 2. The drive.
  if (s.drive_emcy_count > 0)
    return Breach(s, SafetyFaultCause::kDriveEmcy, s.drive_emcy_code, 0.0,
                  "the drive sent EMCY 0x%04X%s%s%s at t = %.4f s", s.drive_emcy_code,
                  s.drive_emcy_text[0] ? " (" : "", s.drive_emcy_text,
                  s.drive_emcy_text[0] ? ")" : "", s.time_s);
  if (s.drive_heartbeat_lost)
    return Breach(s, SafetyFaultCause::kDriveHeartbeatLost, 0.0, 0.0,
                  "the drive's heartbeat is lost (t = %.4f s)", s.time_s);
  if (!s.drive_operation_enabled)
    return Breach(s, SafetyFaultCause::kDriveState, 0.0, 0.0,
                  "the drive is in state \"%s\", not operation enabled (t = %.4f s)", s.drive_state,
                  s.time_s);
  if (s.drive_feedback_age_s > l.drive_feedback_age_s)
    return Breach(s, SafetyFaultCause::kDriveFeedbackStale, s.drive_feedback_age_s,
                  l.drive_feedback_age_s,
                  "the drive's position/velocity feedback is %.4f s old, limit %.4f s (t = %.4f s)",
                  s.drive_feedback_age_s, l.drive_feedback_age_s, s.time_s);

  // 3. The sensor.
  if (RecordSensorFault(&fault_, s.sensor_condition, s.sensor_status, s.sensor_age_s,
                        l.sensor_age_s, s.tick, s.time_s, ""))
    return false;

  // 4. The joint, with the braking distance in the direction of motion. The measured angle is
  // drive_feedback_age old: the joint has moved on by |v| · age since.
  const double d = BrakingDistance(s.velocity_rad_s, s.drive_feedback_age_s);
  const double stop_at = s.velocity_rad_s >= 0 ? s.angle_rad + d : s.angle_rad - d;
  if (s.angle_rad > l.angle_max_rad || stop_at > l.angle_max_rad)
    return Breach(s, SafetyFaultCause::kJointLimit, stop_at, l.angle_max_rad,
                  "the joint at %.5f rad moving at %.4f rad/s would stop at %.5f rad (braking "
                  "distance %.5f rad), beyond angle_max = %.5f rad (t = %.4f s)",
                  s.angle_rad, s.velocity_rad_s, stop_at, d, l.angle_max_rad, s.time_s);
  if (s.angle_rad < l.angle_min_rad || stop_at < l.angle_min_rad)
    return Breach(s, SafetyFaultCause::kJointLimit, stop_at, l.angle_min_rad,
                  "the joint at %.5f rad moving at %.4f rad/s would stop at %.5f rad (braking "
                  "distance %.5f rad), below angle_min = %.5f rad (t = %.4f s)",
                  s.angle_rad, s.velocity_rad_s, stop_at, d, l.angle_min_rad, s.time_s);
  if (std::abs(s.velocity_rad_s) > l.velocity_rad_s)
    return Breach(s, SafetyFaultCause::kJointVelocity, s.velocity_rad_s, l.velocity_rad_s,
                  "the joint velocity %.4f rad/s exceeds the limit %.4f rad/s (t = %.4f s)",
                  s.velocity_rad_s, l.velocity_rad_s, s.time_s);
  if (std::abs(s.current_a) > l.current_a)
    return Breach(s, SafetyFaultCause::kMotorCurrent, s.current_a, l.current_a,
                  "the motor current %.4f A exceeds the limit %.4f A (t = %.4f s)", s.current_a,
                  l.current_a, s.time_s);

  // 5. The interaction with the hand.
  if (std::abs(s.external_torque_nm) > torque_limit_)
    return Breach(s, SafetyFaultCause::kExternalTorque, s.external_torque_nm, torque_limit_,
                  "the external torque %.4f N m exceeds the limit %.4f N m (t = %.4f s)",
                  s.external_torque_nm, torque_limit_, s.time_s);
  if (std::abs(s.contact_force_n) > l.contact_force_n)
    return Breach(s, SafetyFaultCause::kContactForce, s.contact_force_n, l.contact_force_n,
                  "the contact force %.3f N exceeds the limit %.3f N (t = %.4f s)",
                  s.contact_force_n, l.contact_force_n, s.time_s);

  // 6. The command.
  const char* unit = SetpointUnit(kind_);
  switch (kind_) {
    case SetpointKind::kPosition:
      if (s.setpoint > l.angle_max_rad || s.setpoint < l.angle_min_rad)
        return Breach(s, SafetyFaultCause::kSetpointLimit, s.setpoint,
                      s.setpoint > l.angle_max_rad ? l.angle_max_rad : l.angle_min_rad,
                      "the commanded angle %.5f rad is outside [%.5f, %.5f] rad (t = %.4f s)",
                      s.setpoint, l.angle_min_rad, l.angle_max_rad, s.time_s);
      break;
    case SetpointKind::kVelocity:
      if (std::abs(s.setpoint) > l.velocity_rad_s)
        return Breach(s, SafetyFaultCause::kSetpointLimit, s.setpoint, l.velocity_rad_s,
                      "the commanded velocity %.4f rad/s exceeds the limit %.4f rad/s (t = %.4f s)",
                      s.setpoint, l.velocity_rad_s, s.time_s);
      break;
    case SetpointKind::kCurrent:
      if (std::abs(s.setpoint) > l.current_a)
        return Breach(s, SafetyFaultCause::kSetpointLimit, s.setpoint, l.current_a,
                      "the commanded current %.4f A exceeds the limit %.4f A (t = %.4f s)",
                      s.setpoint, l.current_a, s.time_s);
      break;
  }
  const double step = std::abs(s.setpoint - last_setpoint_);
  const double max_step = l.setpoint_rate * period_;
  if (step > max_step)
    return Breach(s, SafetyFaultCause::kSetpointRate, step / period_, l.setpoint_rate,
                  "the command jumped from %.6g to %.6g %s in one tick: %.4g %s, limit %.4g %s "
                  "(t = %.4f s)",
                  last_setpoint_, s.setpoint, unit, step / period_, SetpointRateUnit(kind_),
                  l.setpoint_rate, SetpointRateUnit(kind_), s.time_s);

  if (kind_ == SetpointKind::kPosition) {
    // The drive goes where it is told: the commanded angle, moving at the commanded rate, must be
    // able to stop inside the limits too. This bound holds whatever the measurement's delay (a
    // drive's own following lag, a late TPDO, a starved bus thread): a position-mode drive never
    // passes the last setpoint it accepted by more than the braking distance from it.
    const double v_cmd = (s.setpoint - last_setpoint_) / period_;
    const double dc = BrakingDistance(v_cmd);
    const double command_stop_at = v_cmd >= 0 ? s.setpoint + dc : s.setpoint - dc;
    if (command_stop_at > l.angle_max_rad || command_stop_at < l.angle_min_rad) {
      const bool above = command_stop_at > l.angle_max_rad;
      return Breach(s, SafetyFaultCause::kJointLimit, command_stop_at,
                    above ? l.angle_max_rad : l.angle_min_rad,
                    "the commanded angle %.5f rad moving at %.4f rad/s would stop at %.5f rad "
                    "(braking distance %.5f rad), %s %s = %.5f rad (t = %.4f s)",
                    s.setpoint, v_cmd, command_stop_at, dc, above ? "beyond" : "below",
                    above ? "angle_max" : "angle_min", above ? l.angle_max_rad : l.angle_min_rad,
                    s.time_s);
    }
  }

  // 7. Deadlines.
  if (s.consecutive_deadline_misses >= l.deadline_misses)
    return Breach(s, SafetyFaultCause::kDeadlineMisses,
                  static_cast<double>(s.consecutive_deadline_misses), l.deadline_misses,
                  "%ld consecutive deadlines missed (limit %d) at t = %.4f s",
                  s.consecutive_deadline_misses, l.deadline_misses, s.time_s);

  last_setpoint_ = s.setpoint;
  return true;
}

}  // namespace forcesync::hardware::safety
