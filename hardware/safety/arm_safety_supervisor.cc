#include "hardware/safety/arm_safety_supervisor.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace forcesync::hardware::safety {
SafetyLimits ArmJointLimits(SafetyLimits l) {
  l.contact_force_n = 1.0;
  l.contact_lever_arm_m = 1.0;
  l.external_torque_nm = std::numeric_limits<double>::max();
  l.sensor_age_s = 1.0;
  l.deadline_misses = std::numeric_limits<int>::max();
  return l;
}

ArmSafetySupervisor::ArmSafetySupervisor(const std::vector<Joint>& joints,
                                         const WorkspaceLimits& workspace, double period_s)
    : workspace_(workspace), period_(period_s) {
  std::vector<std::string> problems;
  if (joints.empty()) problems.push_back("an arm needs at least one joint");
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const int id = joints[j].node_id;
    const std::string who = "joint " + std::to_string(j + 1) + ": ";
    if (id < 1 || id > 127)
      problems.push_back(who + "node id " + std::to_string(id) +
                         " is not allowed: a CANopen node id is 1 to 127");
    for (std::size_t k = 0; k < j; ++k)
      if (joints[k].node_id == id)
        problems.push_back(who + "node id " + std::to_string(id) + " is joint " +
                           std::to_string(k + 1) + "'s too: the nodes on one bus need their own");
    for (const std::string& p : Problems(ArmJointLimits(joints[j].limits), "limits."))
      problems.push_back(who + p);
  }
  for (const std::string& p : Problems(workspace, "workspace.")) problems.push_back(p);
  if (!(std::isfinite(period_s) && period_s > 0))
    problems.push_back("the tick period = " + std::to_string(period_s) +
                       " s is not allowed: it must be finite and > 0");
  if (!problems.empty()) {
    std::string text = "ArmSafetySupervisor:";
    for (const std::string& p : problems) text += "\n  " + p;
    throw std::invalid_argument(text);
  }
  joints_.reserve(joints.size());
  for (const Joint& j : joints) {
    joints_.emplace_back(ArmJointLimits(j.limits), j.kind, period_s);
    node_ids_.push_back(j.node_id);
  }
  scratch_.resize(joints.size());
}

void ArmSafetySupervisor::SetReference(int j, double setpoint) {
  joints_.at(j).SetReference(setpoint);
}

bool ArmSafetySupervisor::Breach(const ArmSafetySample& s, SafetyFaultCause cause, double value,
                                 double limit, const char* format, ...) {
  fault_joint_ = -1;
  va_list args;
  va_start(args, format);
  RecordFault(&fault_, cause, s.tick, s.time_s, value, limit, format, args);
  va_end(args);
  return false;
}

bool ArmSafetySupervisor::Check(const ArmSafetySample& s) {
  if (tripped()) return false;
  if (s.joints.size() != joints_.size())
    throw std::invalid_argument("ArmSafetySupervisor::Check: " + std::to_string(s.joints.size()) +
                                " joint samples for " + std::to_string(joints_.size()) + " joints");
  ++checks_;
  const WorkspaceLimits& w = workspace_;

  // 1. The hand's values finite.
  const NamedValue values[] = {{"the hand's x", s.hand_x_m},
                               {"the hand's y", s.hand_y_m},
                               {"the hand's x velocity", s.hand_vx_m_s},
                               {"the hand's y velocity", s.hand_vy_m_s},
                               {"the contact force at the hand", s.contact_force_n},
                               {"the sensor's age", s.sensor_age_s}};
  if (const NamedValue* v = FirstNonFinite(values))
    return Breach(s, SafetyFaultCause::kNonFinite, v->value, 0.0, "%s is %s at t = %.4f s", v->name,
                  std::isnan(v->value) ? "NaN" : "infinite", s.time_s);

  // 2. Each joint: its drive, its motion, its command.
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    SafetySample& js = scratch_[j];
    js = s.joints[j];
    js.tick = s.tick;
    js.time_s = s.time_s;
    js.external_torque_nm = 0.0;
    js.contact_force_n = 0.0;
    js.sensor_age_s = 0.0;
    js.sensor_condition = SensorCondition::kOk;
    js.consecutive_deadline_misses = 0;
    if (!joints_[j].Check(js)) {
      fault_ = joints_[j].fault();
      // The message names the node: the summary says which joint stopped the arm.
      // (At most 250 characters of the joint's sentence: the prefix fits in the rest.)
      std::snprintf(fault_.message, sizeof fault_.message, "joint %d (node %d): %.250s",
                    static_cast<int>(j) + 1, node_ids_[j], joints_[j].fault().message);
      fault_joint_ = static_cast<int>(j);
      return false;
    }
  }

  // 3. The sensor at the hand.
  if (RecordSensorFault(&fault_, s.sensor_condition, s.sensor_status, s.sensor_age_s,
                        w.sensor_age_s, s.tick, s.time_s, " at the hand")) {
    fault_joint_ = -1;
    return false;
  }

  // 4. The workspace, now and a tick (plus the measurement's age) on.
  const double ahead = period_ + s.sensor_age_s;
  const double x1 = s.hand_x_m + s.hand_vx_m_s * ahead, y1 = s.hand_y_m + s.hand_vy_m_s * ahead;
  if (!w.Contains(s.hand_x_m, s.hand_y_m) || !w.Contains(x1, y1)) {
    const bool now = !w.Contains(s.hand_x_m, s.hand_y_m);
    return Breach(s, SafetyFaultCause::kWorkspace, now ? s.hand_x_m : x1, w.x_max_m,
                  "the hand %s (%.4f, %.4f) m%s, outside the workspace [%.4f, %.4f] x [%.4f, "
                  "%.4f] m (t = %.4f s)",
                  now ? "is at" : "would be at", now ? s.hand_x_m : x1, now ? s.hand_y_m : y1,
                  now ? "" : " a tick on", w.x_min_m, w.x_max_m, w.y_min_m, w.y_max_m, s.time_s);
  }

  // 5. The contact force at the hand.
  if (std::abs(s.contact_force_n) > w.contact_force_n)
    return Breach(s, SafetyFaultCause::kContactForce, s.contact_force_n, w.contact_force_n,
                  "the contact force at the hand %.3f N exceeds the limit %.3f N (t = %.4f s)",
                  s.contact_force_n, w.contact_force_n, s.time_s);

  // 6. Deadlines.
  if (s.consecutive_deadline_misses >= w.deadline_misses)
    return Breach(s, SafetyFaultCause::kDeadlineMisses,
                  static_cast<double>(s.consecutive_deadline_misses), w.deadline_misses,
                  "%ld consecutive deadlines missed (limit %d) at t = %.4f s",
                  s.consecutive_deadline_misses, w.deadline_misses, s.time_s);
  return true;
}

void ArmSafetySupervisor::Trip(SafetyFaultCause cause, long tick, double time_s, const char* text,
                               int joint, double value, double limit) {
  if (tripped()) return;
  fault_.cause = cause;
  fault_.tick = tick;
  fault_.time_s = time_s;
  fault_.value = value;
  fault_.limit = limit;
  fault_joint_ = joint >= 0 && joint < num_joints() ? joint : -1;
  if (fault_joint_ >= 0)
    std::snprintf(fault_.message, sizeof fault_.message, "joint %d (node %d): %.250s", joint + 1,
                  node_ids_[joint], text);
  else
    std::snprintf(fault_.message, sizeof fault_.message, "%s", text);
}

void ArmSafetySupervisor::Reset(std::span<const double> setpoints) {
  if (setpoints.size() != joints_.size())
    throw std::invalid_argument("ArmSafetySupervisor::Reset: " + std::to_string(setpoints.size()) +
                                " setpoints for " + std::to_string(joints_.size()) + " joints");
  for (std::size_t j = 0; j < joints_.size(); ++j) joints_[j].Reset(setpoints[j]);
  fault_ = SafetyFault{};
  fault_joint_ = -1;
}

}  // namespace forcesync::hardware::safety
