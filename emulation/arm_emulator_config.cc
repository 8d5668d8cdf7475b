#include "emulation/arm_emulator_config.h"

#include <stdexcept>

namespace forcesync::emulation {
namespace {

using C = ArmEmulatorConfig;

void AddJointKeys(config::KeyTable<C>& t, int j) {
  const std::string p = "joint" + std::to_string(j + 1) + ".";
  const std::string of = " of joint " + std::to_string(j + 1) + "'s EPOS2";
  const auto joint = [j](C& c) -> C::Joint& { return c.joints[static_cast<std::size_t>(j)]; };
  t.Add(config::WholeKey<C>(
      p + "node_id", "the CANopen node id" + of + " (distinct per joint)",
      [joint](C& c) -> std::uint8_t& { return joint(c).node_id; }, 1, 127));
  t.Add(config::WholeKey<C>(
      p + "encoder_lines", "encoder lines per motor revolution" + of + ", 0x2210:01",
      [joint](C& c) -> std::int64_t& { return joint(c).encoder_lines; }, 16, 2500000));
  t.Add(config::FlagKey<C>(p + "invert_direction",
                           "a positive joint angle is a negative motor angle" + of,
                           [joint](C& c) -> bool& { return joint(c).invert_direction; }));
  t.Add(config::NumberKey<C>(p + "gear_ratio", "gear ratio N (motor per joint revolution)" + of,
                             [joint](C& c) -> double& { return joint(c).gear_ratio; })
            .Allowed(config::Positive()));
  t.Add(config::NumberKey<C>(p + "torque_constant", "motor torque constant k_t [N m/A]" + of,
                             [joint](C& c) -> double& { return joint(c).torque_constant; })
            .Allowed(config::Positive("N m/A")));
  t.Add(
      config::NumberKey<C>(p + "efficiency", "gear efficiency eta" + of, [joint](C& c) -> double& {
        return joint(c).efficiency;
      }).Allowed(config::OpenClosed(0, 1, "")));
  t.Add(config::NumberKey<C>(p + "current_limit", "current demand limit [A]" + of,
                             [joint](C& c) -> double& { return joint(c).current_limit; })
            .Allowed(config::Positive("A")));
}

config::KeyTable<C> BuildTable() {
  config::KeyTable<C> t;
  AddJointKeys(t, 0);
  AddJointKeys(t, 1);
  t.Add(config::ChoiceKey<C>(
      "netft.frame",
      "the frame of the Net F/T's F_x, F_y: link2 (the hand's link) | task (the base frame)",
      [](C& c) -> ArmSensorFrame& { return c.frame; },
      {{"link2", ArmSensorFrame::kLink2}, {"task", ArmSensorFrame::kTask}}));
  AddSharedEmulatorKeys(t);
  return t;
}

}  // namespace

ArmEmulatorConfig::ArmEmulatorConfig() { joints[1].node_id = 2; }

const config::KeyTable<ArmEmulatorConfig>& ArmEmulatorConfig::EmulatorKeyTable() {
  static const config::KeyTable<ArmEmulatorConfig> table = BuildTable();
  return table;
}

config::KeyAssignment ArmEmulatorConfig::SetValue(std::string_view key, std::string_view value) {
  const config::KeyTable<ArmEmulatorConfig>& own = EmulatorKeyTable();
  if (own.Has(key)) return own.Set(*this, key, value);
  const std::string_view group = key.substr(0, key.find('.'));
  if (group == "joint1" || group == "joint2" || group == "netft" || group == "world" ||
      group == "epos2" || !arm.Keys().Has(key))
    throw std::invalid_argument(own.UnknownKeyMessage(key) +
                                "; the arm's: see 'forcesync emulate --rig arm --list-keys'");
  return arm.SetValue(key, value);
}

std::vector<config::KeyInfo> ArmEmulatorConfig::EmulatorKeys() const {
  return EmulatorKeyTable().Infos(*this);
}

void ArmEmulatorConfig::Validate() const {
  arm.Validate();
  EmulatorKeyTable().CheckRanges(*this);
  if (joints[0].node_id == joints[1].node_id)
    throw std::invalid_argument("joint2.node_id = " + std::to_string(joints[1].node_id) +
                                " is joint1.node_id's too; the two nodes need distinct ids 1..127");
  for (int j = 0; j < 2; ++j) {
    const std::vector<std::string> problems = hardware::epos2::Problems(UnitConfig(j));
    if (!problems.empty())
      throw std::invalid_argument("the emulated drive of joint " + std::to_string(j + 1) +
                                  " (joint" + std::to_string(j + 1) + ".*): " + problems.front());
  }
}

hardware::epos2::Epos2UnitConfig ArmEmulatorConfig::UnitConfig(int j) const {
  const Joint& d = joints.at(static_cast<std::size_t>(j));
  hardware::epos2::Epos2UnitConfig u;
  u.encoder_lines_per_revolution = d.encoder_lines;
  u.gear_ratio = d.gear_ratio;
  u.invert_direction = d.invert_direction;
  u.torque_constant_nm_per_a = d.torque_constant;
  u.gear_efficiency = d.efficiency;
  return u;
}

ArmEmulatorConfig ResolveArmEmulatorConfig(const config::ConfigRequest& request) {
  std::map<std::string, std::string> origin;
  return ResolveEmulatorConfig<ArmEmulatorConfig>(request, &origin);
}

}  // namespace forcesync::emulation
