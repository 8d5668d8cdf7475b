#include "hardware/rig/joint_mechanics.h"

#include <cstdio>
#include <stdexcept>

#include "hardware/world/hardware_joint_world.h"
#include "hardware/world/sensor_to_joint_mapping.h"

namespace forcesync::hardware::rig {

using safety::SafetyFaultCause;

namespace {
const world::SensorToJointMapping& Checked(const world::SensorToJointMapping& m) {
  const std::vector<std::string> problems = world::Problems(m, "sensor_to_joint.");
  if (!problems.empty()) {
    std::string text = "JointMechanics:";
    for (const std::string& p : problems) text += "\n  " + p;
    throw std::invalid_argument(text);
  }
  return m;
}
}  // namespace

JointMechanics::JointMechanics(const epos2::Epos2Config& drive, const safety::SafetyLimits& limits,
                               const world::SensorToJointMapping& mapping, double period_s)
    : joints_{{drive, limits}},
      mapping_(Checked(mapping)),
      supervisor_(limits, SetpointKindOf(drive.mode), period_s) {}

std::unique_ptr<systems::Diagram> JointMechanics::BuildWorld(
    std::span<epos2::Epos2Drive* const> drives, const world::JointTorqueSensor& sensor,
    world::CommandGate& gate, double period_s) const {
  if (drives.size() != 1 || drives[0] == nullptr)
    throw std::logic_error("JointMechanics::BuildWorld: one drive expected");
  return world::BuildHardwareJointWorld(*drives[0], sensor, gate, period_s);
}

bool JointMechanics::Check(std::span<const safety::SafetySample> joints) {
  if (joints.size() != 1)
    throw std::invalid_argument("JointMechanics::Check: one joint sample expected");
  return supervisor_.Check(joints[0]);
}

void JointMechanics::Trip(SafetyFaultCause cause, long tick, double time_s, const char* text, int,
                          double value) {
  supervisor_.Trip(cause, tick, time_s, text, value);
}

int JointMechanics::fault_node_id() const {
  switch (supervisor_.fault().cause) {
    case SafetyFaultCause::kNone:
    case SafetyFaultCause::kSensorStale:
    case SafetyFaultCause::kSensorSaturated:
    case SafetyFaultCause::kSensorStatus:
    case SafetyFaultCause::kExternalTorque:
    case SafetyFaultCause::kContactForce:
    case SafetyFaultCause::kWorkspace:
    case SafetyFaultCause::kDeadlineMisses:
    case SafetyFaultCause::kNonFinite:
    case SafetyFaultCause::kRunError:
      return 0;
    default:
      return joints_[0].drive.node_id;
  }
}

std::string JointMechanics::DescribeLimits() const {
  const safety::SafetyLimits& l = joints_[0].limits;
  char text[512];
  std::snprintf(text, sizeof text,
                "angle [%.4f, %.4f] rad, |velocity| %.3g rad/s, braking %.3g rad/s^2, |current| "
                "%.3g A, |torque| %.3g N m (= %.3g N x %.3g m unless set), |force| %.3g N, "
                "setpoint rate %.3g %s, sensor age %.3g s, %d consecutive deadline misses",
                l.angle_min_rad, l.angle_max_rad, l.velocity_rad_s, l.braking_deceleration_rad_s2,
                l.current_a, l.EffectiveExternalTorque(), l.contact_force_n, l.contact_lever_arm_m,
                l.contact_force_n, l.setpoint_rate,
                safety::SetpointRateUnit(supervisor_.setpoint_kind()), l.sensor_age_s,
                l.deadline_misses);
  return text;
}

std::string JointMechanics::DescribeTareBias(const netft::NetFtWrench& bias,
                                             std::span<const double>, double* at_controller) const {
  const double torque = world::TorqueAboutJointAxis(mapping_, bias);
  *at_controller = torque;
  char text[64];
  std::snprintf(text, sizeof text, "%.5f N m about the joint", torque);
  return text;
}

}  // namespace forcesync::hardware::rig
