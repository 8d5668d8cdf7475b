#include "emulation/rig_emulator_config.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "study/usage_error.h"
#include "tests/support/key_refusal.h"
#include "tests/support/test_directory.h"

namespace forcesync::emulation {
namespace {

namespace fs = std::filesystem;

using test::KeyRefusal;

TEST(RigEmulatorConfigTest, EmulatorKeysAndWristKeysInOneConfig) {
  RigEmulatorConfig c;
  c.SetValue("epos2.node_id", "3");
  c.SetValue("epos2.encoder_lines", "1024");
  c.SetValue("epos2.invert_direction", "true");
  c.SetValue("netft.axis", "fy");
  c.SetValue("netft.sign", "-1");
  c.SetValue("netft.lever_arm", "0.04");
  c.SetValue("netft.counts_per_force", "1000");
  c.SetValue("netft.rate", "500");
  c.SetValue("world.start", "boot");
  c.SetValue("world.start_delay", "0.25");
  c.SetValue("world.log_period", "0");
  c.SetValue("human.k_h", "3");  // the wrist's
  c.SetValue("motor.N", "100");
  EXPECT_NO_THROW(c.Validate());
  EXPECT_EQ(c.node_id, 3);
  EXPECT_EQ(c.world_start, WorldStart::kBoot);
  EXPECT_EQ(c.wrist.loop.human.k_h, 3.0);
  const hardware::epos2::Epos2UnitConfig u = c.UnitConfig();
  EXPECT_EQ(u.encoder_lines_per_revolution, 1024);
  EXPECT_EQ(u.gear_ratio, 100.0);  // motor.N
  EXPECT_TRUE(u.invert_direction);
  EXPECT_EQ(u.torque_constant_nm_per_a, c.wrist.motor.torque_constant);
  EXPECT_EQ(u.gear_efficiency, c.wrist.motor.efficiency);
  EXPECT_EQ(c.Mapping().axis(), NetFtAxisMapping::Axis::kFy);
  EXPECT_EQ(c.Mapping().sign(), -1.0);
  EXPECT_EQ(c.Calibration().counts_per_force_N(), 1000.0);
  // Keys() lists the emulator's first, then the wrist's, with the current values.
  const auto keys = c.Keys();
  ASSERT_FALSE(keys.empty());
  EXPECT_EQ(keys.front().key, "epos2.node_id");
  EXPECT_EQ(keys.front().value, "3");
  bool wrist_key = false;
  for (const auto& k : keys) wrist_key |= k.key == "human.k_h" && k.value == "3";
  EXPECT_TRUE(wrist_key);
}

TEST(RigEmulatorConfigTest, BadValuesAreRefusedNamingTheKey) {
  const RigEmulatorConfig c;
  EXPECT_EQ(KeyRefusal(c, "epos2.node_id", "0"),
            "epos2.node_id = 0 is out of range; allowed: a whole number from 1 to 127");
  EXPECT_EQ(KeyRefusal(c, "epos2.node_id", "one"),
            "epos2.node_id: 'one' is not a whole number; allowed: a whole number from 1 to 127");
  EXPECT_EQ(KeyRefusal(c, "epos2.encoder_lines", "8"),
            "epos2.encoder_lines = 8 is out of range; allowed: a whole number from 16 to "
            "2500000");
  EXPECT_EQ(KeyRefusal(c, "netft.rate", "0"),
            "netft.rate = 0 is out of range; allowed: (0, 10000] Hz");
  EXPECT_EQ(KeyRefusal(c, "netft.sign", "2"), "netft.sign = 2 is out of range; allowed: 1 or -1");
  EXPECT_EQ(KeyRefusal(c, "netft.lever_arm", "-0.1"),
            "netft.lever_arm = -0.1 is out of range; allowed: > 0 m");
  EXPECT_EQ(KeyRefusal(c, "netft.axis", "z"),
            "netft.axis: 'z' is unknown; allowed: fx, fy, fz, tx, ty, tz");
  EXPECT_EQ(KeyRefusal(c, "netft.range_torque", "nan"),
            "netft.range_torque = nan is out of range; allowed: > 0 N m");
  EXPECT_EQ(KeyRefusal(c, "world.start", "now"),
            "world.start: 'now' is unknown; allowed: enable, boot");
  EXPECT_EQ(KeyRefusal(c, "epos2.invert_direction", "maybe"),
            "epos2.invert_direction: 'maybe' is not a boolean; allowed: true | false (also "
            "yes | no, on | off, 1 | 0)");
  EXPECT_EQ(KeyRefusal(c, "netft.seed", "-1"),
            "netft.seed = -1 is out of range; allowed: a whole number from 0 to 4294967295");
  // Unknown keys: the emulator's own groups list its keys; others also say where to look.
  EXPECT_EQ(KeyRefusal(c, "netft.host", "x")
                .rfind("unknown key 'netft.host'; the emulator's keys: "
                       "epos2.node_id, ",
                       0),
            0u);
  const std::string other = KeyRefusal(c, "humann.k_h", "2");
  EXPECT_EQ(other.rfind("unknown key 'humann.k_h'; the emulator's keys: ", 0), 0u) << other;
  EXPECT_NE(other.find("the wrist's: see 'forcesync emulate --list-keys'"), std::string::npos);
  // The wrist's own refusals come through unchanged.
  EXPECT_NE(KeyRefusal(c, "human.k_h", "-1").find("human.k_h"), std::string::npos);
  // The units must make a drive the master can talk to.
  EXPECT_NE(KeyRefusal(c, "motor.N", "200000").find("the emulated drive's units"),
            std::string::npos);
}

TEST(RigEmulatorConfigTest, SetValueLeavesTheConfigUnchangedOnError) {
  RigEmulatorConfig c;
  EXPECT_THROW(c.SetValue("epos2.node_id", "300"), std::invalid_argument);
  EXPECT_EQ(c.node_id, 1);
}

class ResolveTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }
  std::string Write(const std::string& text) {
    const fs::path p = dir_ / "rig.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  forcesync::test::TestDirectory scratch_{"rig_emulator_config"};
  fs::path dir_;
};

TEST_F(ResolveTest, PrecedenceIsFileThenFlagsThenSets) {
  config::ConfigRequest request;
  request.config_file = Write("epos2:\n  node_id: 4\nnetft: {axis: tx}\nhuman:\n  k_h: 5\n");
  request.flags.push_back({"--node-id", "epos2.node_id", "6"});
  request.sets = {"human.k_h=7", "world.start=boot"};
  const ResolvedRigEmulatorConfig r = ResolveRigEmulatorConfig(request);
  EXPECT_EQ(r.config.node_id, 6);
  EXPECT_EQ(r.config.axis, NetFtAxisMapping::Axis::kTx);
  EXPECT_EQ(r.config.wrist.loop.human.k_h, 7.0);
  EXPECT_EQ(r.config.world_start, WorldStart::kBoot);
  EXPECT_EQ(r.origin.at("epos2.node_id"), "--node-id 6");
  EXPECT_NE(r.origin.at("netft.axis").find("rig.yaml:3"), std::string::npos);
}

TEST_F(ResolveTest, ErrorsNameWhereTheKeyWasSet) {
  config::ConfigRequest request;
  request.config_file = Write("epos2:\n  node_id: 200\n");
  try {
    ResolveRigEmulatorConfig(request);
    FAIL();
  } catch (const study::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("rig.yaml:2: epos2.node_id = 200 is out of range"),
              std::string::npos)
        << e.what();
  }
  request.config_file = Write("netft:\n  axis: fx\n  lever_arm: 0\n");
  try {
    ResolveRigEmulatorConfig(request);
    FAIL();
  } catch (const study::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("netft.lever_arm = 0 is out of range; allowed: > 0 m "
                                         "(set by "),
              std::string::npos)
        << e.what();
  }
  request.config_file.clear();
  request.sets = {"human.k_h"};
  EXPECT_THROW(ResolveRigEmulatorConfig(request), study::UsageError);
  request.sets.clear();
  request.config_file = (dir_ / "missing.yaml").string();
  EXPECT_THROW(ResolveRigEmulatorConfig(request), study::UsageError);
}

}  // namespace
}  // namespace forcesync::emulation
