#include "hardware/rig/arm_rig_config.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace forcesync::hardware::rig {

namespace {

using A = ArmRigConfig;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The joint's own limits among the wrist's limits.* keys (the rest are the arm's, at the hand).
bool IsJointLimitKey(std::string_view key) {
  for (const char* k :
       {"limits.angle_min", "limits.angle_max", "limits.velocity", "limits.braking_deceleration",
        "limits.current", "limits.setpoint_rate", "limits.drive_feedback_age"})
    if (key == k) return true;
  return false;
}

template <class Ref>
config::KeyEntry<A> ArmNumber(std::string key, std::string help, Ref ref,
                              config::Interval allowed) {
  return config::NumberKey<A>(std::move(key), std::move(help), ref).Allowed(std::move(allowed));
}

config::KeyTable<A> BuildTable() {
  using world::SensorAxis;
  config::KeyTable<A> t;
  const config::KeyTable<JointRigConfig>& wrist = JointRigConfig::Table();
  for (const config::KeyEntry<JointRigConfig>& e : wrist.entries())
    if (JointRigConfig::IsCommonKey(e.key))
      t.Add(config::Rebased<A>(
          e, e.key, [](auto& c) -> auto& { return c.rig; }));
  for (int j = 0; j < 2; ++j) {
    const std::string prefix = "joint" + std::to_string(j + 1) + ".";
    for (const config::KeyEntry<JointRigConfig>& e : wrist.entries())
      if (e.key.rfind("epos2.", 0) == 0 || IsJointLimitKey(e.key))
        t.Add(config::Rebased<A>(
            e, prefix + e.key, [j](auto& c) -> auto& { return c.joints[j]; }));
  }
  t.Add(config::ChoiceKey<A>(
      "joints.mode",
      "current (the inner loop's joint torques as motor currents) | position (the drives close "
      "their own loops on the controller's q_d)",
      [](A& c) -> epos2::Epos2Mode& { return c.mode; },
      {{"current", epos2::Epos2Mode::kCurrent}, {"position", epos2::Epos2Mode::kPosition}}));
  using Plane = std::array<SensorAxis, 2>;
  t.Add(config::ChoiceKey<A>(
      "sensor_to_hand.in_plane",
      "the two sensor axes in the arm's plane, the first then the second counter-clockwise about "
      "the joint axes",
      [](A& c) -> Plane& { return c.hand.in_plane; },
      {{"xy", Plane{SensorAxis::kX, SensorAxis::kY}},
       {"yz", Plane{SensorAxis::kY, SensorAxis::kZ}},
       {"zx", Plane{SensorAxis::kZ, SensorAxis::kX}},
       {"yx", Plane{SensorAxis::kY, SensorAxis::kX}},
       {"zy", Plane{SensorAxis::kZ, SensorAxis::kY}},
       {"xz", Plane{SensorAxis::kX, SensorAxis::kZ}}}));
  t.Add(ArmNumber(
      "sensor_to_hand.mounting_angle",
      "the first in-plane axis' angle from the last link (elbow -> hand), counter-clockwise [rad]",
      [](A& c) -> double& { return c.hand.mounting_angle_rad; }, config::AnyFinite("rad")));
  t.Add(ArmNumber(
            "sensor_to_hand.sign",
            "+1 | -1: the sign that makes f the force the robot applies to the human along x "
            "(-1: the handle on the sensor's tool side)",
            [](A& c) -> double& { return c.hand.sign; }, config::AnyFinite())
            .Required());
  for (const auto& [key, help, field] : {std::tuple{"workspace.x_min", "lowest x of the hand [m]",
                                                    &safety::WorkspaceLimits::x_min_m},
                                         std::tuple{"workspace.x_max", "highest x of the hand [m]",
                                                    &safety::WorkspaceLimits::x_max_m},
                                         std::tuple{"workspace.y_min", "lowest y of the hand [m]",
                                                    &safety::WorkspaceLimits::y_min_m},
                                         std::tuple{"workspace.y_max", "highest y of the hand [m]",
                                                    &safety::WorkspaceLimits::y_max_m}}) {
    const auto member = field;
    t.Add(ArmNumber(
              key, help, [member](A& c) -> double& { return c.workspace.*member; },
              config::AnyFinite("m"))
              .Required());
  }
  t.Add(ArmNumber(
      "limits.contact_force",
      "|F| limit at the hand [N] (ISO/TS 15066 hands and fingers, quasi-static)",
      [](A& c) -> double& { return c.workspace.contact_force_n; }, config::AnyFinite("N")));
  t.Add(ArmNumber(
            "limits.sensor_age", "oldest force/torque record the controller may use [s]",
            [](A& c) -> double& { return c.workspace.sensor_age_s; }, config::AnyFinite("s"))
            .Required());
  t.Add(config::WholeKey<A>(
      "limits.deadline_misses", "consecutive missed deadlines that end the run",
      [](A& c) -> int& { return c.workspace.deadline_misses; }, 1, 1000000));
  return t;
}

}  // namespace

ArmRigConfig::ArmRigConfig() {
  for (int j = 0; j < 2; ++j) joints[j].drive.node_id = static_cast<std::uint8_t>(j + 1);
  hand.sign = kNaN;
}

const config::KeyTable<ArmRigConfig>& ArmRigConfig::Table() {
  static const config::KeyTable<ArmRigConfig> table = BuildTable();
  return table;
}

config::KeyAssignment ArmRigConfig::SetValue(std::string_view key, std::string_view value) {
  return Table().Set(*this, key, value);
}

bool ArmRigConfig::IsKey(std::string_view key) { return Table().Has(key); }

std::vector<config::KeyInfo> ArmRigConfig::Keys() const { return Table().Infos(*this); }

epos2::Epos2Config ArmRigConfig::Drive(int j) const {
  epos2::Epos2Config d = joints.at(j).drive;
  d.mode = mode;
  return d;
}

std::vector<std::string> ArmRigConfig::Problems() const {
  std::vector<std::string> out =
      config::KeyTableProblems(Table(), *this, [](const std::string&) { return true; });
  for (int j = 0; j < 2; ++j) {
    const std::string prefix = "joint" + std::to_string(j + 1) + ".";
    for (std::string& p :
         rig.JointRules(Drive(j), safety::ArmJointLimits(joints[j].limits), prefix))
      out.push_back(std::move(p));
  }
  if (joints[0].drive.node_id == joints[1].drive.node_id)
    out.push_back("joint2.epos2.node_id = " + std::to_string(joints[1].drive.node_id) +
                  " is not allowed: it is joint1.epos2.node_id too; the nodes on one bus need "
                  "their own ids (each drive's DIP switches)");
  if (!std::isnan(hand.sign))
    for (std::string& p : world::Problems(hand, "sensor_to_hand.")) out.push_back(std::move(p));
  for (std::string& p : safety::Problems(workspace, "workspace.", "limits."))
    if (p.find("is missing") == std::string::npos) out.push_back(std::move(p));
  for (std::string& p : rig.CommonRules()) out.push_back(std::move(p));
  return out;
}

std::unique_ptr<ArmMechanics> ArmRigConfig::Mechanics() const {
  const std::vector<std::string> problems = Problems();
  if (!problems.empty()) {
    std::string text = "the arm's rig configuration is incomplete or wrong:";
    for (const std::string& p : problems) text += "\n  " + p;
    throw std::invalid_argument(text);
  }
  return std::make_unique<ArmMechanics>(
      std::array<RigMechanics::Joint, 2>{RigMechanics::Joint{Drive(0), joints[0].limits},
                                         RigMechanics::Joint{Drive(1), joints[1].limits}},
      geometry, hand, workspace, rig.period_s);
}

}  // namespace forcesync::hardware::rig
