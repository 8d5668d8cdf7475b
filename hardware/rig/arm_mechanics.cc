#include "hardware/rig/arm_mechanics.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "hardware/world/hardware_arm_world.h"

namespace forcesync::hardware::rig {

namespace {

std::vector<safety::ArmSafetySupervisor::Joint> SupervisedJoints(
    const std::array<RigMechanics::Joint, 2>& joints) {
  std::vector<safety::ArmSafetySupervisor::Joint> out;
  for (const RigMechanics::Joint& j : joints)
    out.push_back({j.drive.node_id, j.limits, SetpointKindOf(j.drive.mode)});
  return out;
}

world::JointDriveTrain TrainOf(const epos2::Epos2Config& d) {
  // The drive's units turn a joint-side current into the motor's direction (invert_direction).
  return {d.units.gear_ratio, d.units.gear_efficiency, d.units.torque_constant_nm_per_a, 1.0};
}

const std::array<RigMechanics::Joint, 2>& Checked(const std::array<RigMechanics::Joint, 2>& j,
                                                  const world::SensorToHandMapping& hand,
                                                  const world::TwoLinkKinematics& geometry) {
  std::vector<std::string> problems;
  auto position = [](epos2::Epos2Mode m) {
    return m == epos2::Epos2Mode::kPosition || m == epos2::Epos2Mode::kProfilePosition;
  };
  const epos2::Epos2Mode a = j[0].drive.mode, b = j[1].drive.mode;
  if (!((a == epos2::Epos2Mode::kCurrent && b == a) || (position(a) && position(b))))
    problems.push_back(
        "the joints' drive mode must be current for both (the inner loop's torques) or position "
        "for both (the drives close their own loops): the arm's controller gives no joint "
        "velocities");
  for (int k = 0; k < 2; ++k)
    for (const std::string& p :
         world::Problems(TrainOf(j[k].drive), "joint" + std::to_string(k + 1) + ".epos2."))
      problems.push_back(p);
  for (const std::string& p : world::Problems(hand, "sensor_to_hand.")) problems.push_back(p);
  for (const std::string& p : world::Problems(geometry, "arm.")) problems.push_back(p);
  if (!problems.empty()) {
    std::string text = "ArmMechanics:";
    for (const std::string& p : problems) text += "\n  " + p;
    throw std::invalid_argument(text);
  }
  return j;
}

}  // namespace

ArmMechanics::ArmMechanics(const std::array<Joint, 2>& joints,
                           const world::TwoLinkKinematics& geometry,
                           const world::SensorToHandMapping& hand,
                           const safety::WorkspaceLimits& workspace, double period_s)
    : joints_(Checked(joints, hand, geometry).begin(), joints.end()),
      trains_{TrainOf(joints[0].drive), TrainOf(joints[1].drive)},
      arm_(geometry),
      hand_(hand),
      supervisor_(SupervisedJoints(joints), workspace, period_s) {}

world::SensorToJointMapping ArmMechanics::sensor_mapping() const {
  world::SensorToJointMapping m;
  m.axis = world::SensorAxis::kZ;
  m.sign = 1.0;
  m.lever_arm_m = 0.0;
  return m;
}

std::unique_ptr<systems::Diagram> ArmMechanics::BuildWorld(
    std::span<epos2::Epos2Drive* const> drives, const world::JointTorqueSensor& sensor,
    world::CommandGate& gate, double period_s) const {
  if (drives.size() != 2 || drives[0] == nullptr || drives[1] == nullptr)
    throw std::logic_error("ArmMechanics::BuildWorld: two drives expected");
  return world::BuildHardwareArmWorld({drives[0], drives[1]}, trains_, arm_, sensor, hand_, gate,
                                      period_s);
}

bool ArmMechanics::Check(std::span<const safety::SafetySample> joints) {
  if (joints.size() != 2)
    throw std::invalid_argument("ArmMechanics::Check: two joint samples expected");
  const safety::SafetySample& first = joints[0];
  const Eigen::Vector2d q(joints[0].angle_rad, joints[1].angle_rad);
  const Eigen::Vector2d qdot(joints[0].velocity_rad_s, joints[1].velocity_rad_s);
  const Eigen::Vector2d x = arm_.Tip(q);
  const Eigen::Vector2d v = arm_.TipVelocity(q, qdot);
  safety::ArmSafetySample s;
  s.tick = first.tick;
  s.time_s = first.time_s;
  s.joints = joints;
  s.hand_x_m = x[0];
  s.hand_y_m = x[1];
  s.hand_vx_m_s = v[0];
  s.hand_vy_m_s = v[1];
  s.contact_force_n = first.contact_force_n;
  s.sensor_age_s = first.sensor_age_s;
  s.sensor_condition = first.sensor_condition;
  s.sensor_status = first.sensor_status;
  s.consecutive_deadline_misses = first.consecutive_deadline_misses;
  return supervisor_.Check(s);
}

void ArmMechanics::Trip(safety::SafetyFaultCause cause, long tick, double time_s, const char* text,
                        int joint, double value) {
  supervisor_.Trip(cause, tick, time_s, text, joint, value);
}

std::string ArmMechanics::DescribeLimits() const {
  std::string out;
  char text[512];
  for (int j = 0; j < 2; ++j) {
    const safety::SafetyLimits& l = joints_[j].limits;
    std::snprintf(text, sizeof text,
                  "joint %d (node %d): angle [%.4f, %.4f] rad, |velocity| %.3g rad/s, braking "
                  "%.3g rad/s^2, |current| %.3g A, setpoint rate %.3g %s; ",
                  j + 1, joints_[j].drive.node_id, l.angle_min_rad, l.angle_max_rad,
                  l.velocity_rad_s, l.braking_deceleration_rad_s2, l.current_a, l.setpoint_rate,
                  safety::SetpointRateUnit(SetpointKindOf(joints_[j].drive.mode)));
    out += text;
  }
  const safety::WorkspaceLimits& w = supervisor_.workspace();
  std::snprintf(text, sizeof text,
                "the hand inside [%.4f, %.4f] x [%.4f, %.4f] m, |F| at the hand %.3g N, sensor "
                "age %.3g s, %d consecutive deadline misses",
                w.x_min_m, w.x_max_m, w.y_min_m, w.y_max_m, w.contact_force_n, w.sensor_age_s,
                w.deadline_misses);
  return out + text;
}

RigMechanics::StartCheck ArmMechanics::CheckStart(std::span<const double> angles,
                                                  std::span<const double> start) const {
  StartCheck c;
  c.name = "hand inside the workspace";
  if (angles.size() != 2 || start.size() != 2)
    throw std::invalid_argument("ArmMechanics::CheckStart: two angles expected");
  const safety::WorkspaceLimits& w = supervisor_.workspace();
  const Eigen::Vector2d now = arm_.Tip({angles[0], angles[1]});
  const Eigen::Vector2d at_start = arm_.Tip({start[0], start[1]});
  char text[400];
  if (!w.Contains(now[0], now[1]) || !w.Contains(at_start[0], at_start[1])) {
    const bool here = !w.Contains(now[0], now[1]);
    const Eigen::Vector2d& x = here ? now : at_start;
    std::snprintf(text, sizeof text,
                  "the hand %s (%.4f, %.4f) m, outside the workspace [%.4f, %.4f] x [%.4f, %.4f] "
                  "m: %s",
                  here ? "is at" : "would start at", x[0], x[1], w.x_min_m, w.x_max_m, w.y_min_m,
                  w.y_max_m,
                  here ? "move the arm inside by hand (drives disabled) before the run"
                       : "the controller's start pose (arm.q1, arm.q2) or the workspace is wrong");
    c.ok = false;
  } else {
    std::snprintf(text, sizeof text,
                  "the hand at (%.4f, %.4f) m, starting at (%.4f, %.4f) m, inside [%.4f, %.4f] x "
                  "[%.4f, %.4f] m",
                  now[0], now[1], at_start[0], at_start[1], w.x_min_m, w.x_max_m, w.y_min_m,
                  w.y_max_m);
  }
  c.detail = text;
  return c;
}

std::string ArmMechanics::DescribeTareBias(const netft::NetFtWrench& bias,
                                           std::span<const double> q, double* at_controller) const {
  const double f = world::InteractionForceAlongX(hand_, q.size() > 0 ? q[0] : 0.0,
                                                 q.size() > 1 ? q[1] : 0.0, bias);
  *at_controller = f;
  char text[64];
  std::snprintf(text, sizeof text, "%.4f N along x at the hand", f);
  return text;
}

}  // namespace forcesync::hardware::rig
