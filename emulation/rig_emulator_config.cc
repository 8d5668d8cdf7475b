#include "emulation/rig_emulator_config.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "config/usage_error.h"

namespace forcesync::emulation {
namespace {

using C = RigEmulatorConfig;
using config::Closed;
using config::NumberKey;
using config::Positive;

config::KeyTable<RigEmulatorConfig> BuildTable() {
  config::KeyTable<C> t;
  t.Add(config::WholeKey<C>(
      "epos2.node_id", "the emulated EPOS2's node id (also --node-id)",
      [](C& c) -> std::uint8_t& { return c.node_id; }, 1, 127));
  t.Add(config::WholeKey<C>(
      "epos2.encoder_lines", "encoder lines per motor revolution, 0x2210:01 (4 counts each)",
      [](C& c) -> std::int64_t& { return c.encoder_lines; }, 16, 2500000));
  t.Add(config::FlagKey<C>("epos2.invert_direction",
                           "a positive joint angle is a negative motor angle",
                           [](C& c) -> bool& { return c.invert_direction; }));
  t.Add(config::ChoiceKey<C>("netft.axis", "the sensor axis that reads the joint's load",
                             [](C& c) -> NetFtAxisMapping::Axis& { return c.axis; },
                             {{"fx", NetFtAxisMapping::Axis::kFx},
                              {"fy", NetFtAxisMapping::Axis::kFy},
                              {"fz", NetFtAxisMapping::Axis::kFz},
                              {"tx", NetFtAxisMapping::Axis::kTx},
                              {"ty", NetFtAxisMapping::Axis::kTy},
                              {"tz", NetFtAxisMapping::Axis::kTz}}));
  config::Interval sign = Closed(-1, 1);
  sign.text = "1 or -1";
  t.Add(NumberKey<C>("netft.sign",
                     "1: that axis points along the joint's positive axis; -1: opposite",
                     [](C& c) -> double& { return c.axis_sign; })
            .Allowed(sign));
  t.Add(NumberKey<C>("netft.lever_arm", "distance of a force axis from the joint axis [m]",
                     [](C& c) -> double& { return c.lever_arm_m; })
            .Allowed(Positive("m")));
  AddSharedEmulatorKeys(t);
  return t;
}

std::string EmulatorKeyList() {
  std::string s;
  for (const auto& e : RigEmulatorConfig::EmulatorKeyTable().entries())
    s += (s.empty() ? "" : ", ") + e.key;
  return s;
}

}  // namespace

const config::KeyTable<RigEmulatorConfig>& RigEmulatorConfig::EmulatorKeyTable() {
  static const config::KeyTable<RigEmulatorConfig> table = BuildTable();
  return table;
}

config::KeyAssignment RigEmulatorConfig::SetValue(std::string_view key, std::string_view value) {
  const config::KeyTable<RigEmulatorConfig>& own = EmulatorKeyTable();
  if (own.Has(key)) return own.Set(*this, key, value);
  const std::string_view group = key.substr(0, key.find('.'));
  if (group == "epos2" || group == "netft" || group == "world")
    throw std::invalid_argument("unknown key '" + std::string(key) +
                                "'; the emulator's keys: " + EmulatorKeyList());
  if (!wrist.Keys().Has(key))
    throw std::invalid_argument("unknown key '" + std::string(key) +
                                "'; the emulator's keys: " + EmulatorKeyList() +
                                "; the wrist's: see 'forcesync emulate --list-keys'");
  return wrist.SetValue(key, value);
}

std::vector<config::KeyInfo> RigEmulatorConfig::EmulatorKeys() const {
  return EmulatorKeyTable().Infos(*this);
}

std::vector<config::KeyInfo> RigEmulatorConfig::Keys() const {
  std::vector<config::KeyInfo> keys = EmulatorKeys();
  for (const config::KeyInfo& k : wrist.KeyInfos()) keys.push_back(k);
  return keys;
}

void RigEmulatorConfig::Validate() const {
  wrist.Validate();
  EmulatorKeyTable().CheckRanges(*this);
  config::Require(axis_sign == 1.0 || axis_sign == -1.0, "netft.sign", axis_sign, "1 or -1");
  const std::vector<std::string> problems = hardware::epos2::Problems(UnitConfig());
  if (!problems.empty())
    throw std::invalid_argument(
        "the emulated drive's units (motor.N, motor.k_t, motor.efficiency, epos2.*): " +
        problems.front());
}

hardware::epos2::Epos2UnitConfig RigEmulatorConfig::UnitConfig() const {
  hardware::epos2::Epos2UnitConfig u;
  u.encoder_lines_per_revolution = encoder_lines;
  u.gear_ratio = wrist.motor.gear_ratio;
  u.invert_direction = invert_direction;
  u.torque_constant_nm_per_a = wrist.motor.torque_constant;
  u.gear_efficiency = wrist.motor.efficiency;
  return u;
}

NetFtAxisMapping RigEmulatorConfig::Mapping() const {
  return NetFtAxisMapping(axis, axis_sign, lever_arm_m);
}

hardware::netft::NetFtCalibration EmulatorSharedConfig::Calibration() const {
  return hardware::netft::NetFtCalibration(counts_per_force, counts_per_torque);
}

ResolvedRigEmulatorConfig ResolveRigEmulatorConfig(const config::ConfigRequest& request) {
  ResolvedRigEmulatorConfig out;
  out.config = ResolveEmulatorConfig<RigEmulatorConfig>(request, &out.origin);
  return out;
}

}  // namespace forcesync::emulation
