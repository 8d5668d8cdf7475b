// ArmRigConfig: the keys of examples/rigs/emulated_arm.yaml make a complete config; each value the
// integrator must give is named while unset; the rules between keys name their jointJ.-prefixed
// keys (node ids, the master's id, the braking deceleration against the drive's quick stop); the
// workspace's edges; unknown keys list the known ones; joints.mode sets both drives; and
// Mechanics() refuses a config with problems.

#include "hardware/rig/arm_rig_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "config/yaml_config_reader.h"

namespace forcesync::hardware::rig {
namespace {

using ::testing::HasSubstr;
using Keys = std::vector<std::pair<std::string, std::string>>;

bool Mentions(const std::vector<std::string>& problems, const std::string& text) {
  return std::any_of(problems.begin(), problems.end(),
                     [&](const std::string& p) { return p.find(text) != std::string::npos; });
}

std::string All(const std::vector<std::string>& problems) {
  std::string out;
  for (const std::string& p : problems) out += p + "\n";
  return out;
}

Keys JointKeys(int j, const std::string& node, const std::string& angle_min,
               const std::string& angle_max) {
  const std::string J = "joint" + std::to_string(j) + ".";
  return {{J + "epos2.node_id", node},
          {J + "epos2.encoder_lines", "500"},
          {J + "epos2.gear_ratio", "50"},
          {J + "epos2.torque_constant", "0.0259"},
          {J + "epos2.gear_efficiency", "0.8"},
          {J + "epos2.invert_direction", "false"},
          {J + "epos2.continuous_current_limit", "6.0"},
          {J + "epos2.output_current_limit", "10.0"},
          {J + "epos2.max_following_error", "0.2"},
          {J + "epos2.max_velocity", "5.0"},
          {J + "epos2.quick_stop_deceleration", "30"},
          {J + "epos2.heartbeat_period", "0.01"},
          {J + "epos2.heartbeat_timeout", "0.5"},
          {J + "epos2.master_heartbeat_timeout", "0.5"},
          {J + "epos2.status_every_n_syncs", "2"},
          {J + "epos2.state_transition_timeout", "3.0"},
          {J + "epos2.boot_timeout", "5.0"},
          {J + "limits.angle_min", angle_min},
          {J + "limits.angle_max", angle_max},
          {J + "limits.velocity", "3.0"},
          {J + "limits.braking_deceleration", "30"},
          {J + "limits.current", "8.0"},
          {J + "limits.setpoint_rate", "20000"},
          {J + "limits.drive_feedback_age", "0.2"}};
}

// The rig keys of examples/rigs/emulated_arm.yaml (its controller's keys aside).
Keys EmulatedArmKeys() {
  Keys k = {{"can.uri", "slcan:/dev/pts/0?bitrate=1000000"},
            {"can.master_node_id", "127"},
            {"can.master_heartbeat_period", "0.01"},
            {"can.sdo_timeout", "1.0"},
            {"joints.mode", "current"}};
  for (const auto& e : JointKeys(1, "1", "-1.8", "-0.2")) k.push_back(e);
  for (const auto& e : JointKeys(2, "2", "0.6", "3.0")) k.push_back(e);
  for (const auto& e : Keys{{"netft.address", "127.0.0.1"},
                            {"netft.port", "49152"},
                            {"netft.counts_per_force", "1000000"},
                            {"netft.counts_per_torque", "1000000"},
                            {"netft.start_timeout", "1.0"},
                            {"sensor_to_hand.in_plane", "xy"},
                            {"sensor_to_hand.mounting_angle", "0.0"},
                            {"sensor_to_hand.sign", "-1"},
                            {"tare.when", "disabled"},
                            {"tare.duration", "0.3"},
                            {"tare.min_samples", "100"},
                            {"tare.max_force", "5.0"},
                            {"tare.max_torque", "0.3"},
                            {"tare.max_spread", "0.5"},
                            {"tare.max_velocity", "0.05"},
                            {"workspace.x_min", "0.0"},
                            {"workspace.x_max", "0.38"},
                            {"workspace.y_min", "-0.1"},
                            {"workspace.y_max", "0.1"},
                            {"limits.contact_force", "140"},
                            {"limits.sensor_age", "0.2"},
                            {"limits.deadline_misses", "100"},
                            {"realtime.pacing", "clock"},
                            {"realtime.priority", "80"},
                            {"realtime.cpu", "1"},
                            {"realtime.lock_memory", "true"},
                            {"realtime.require", "false"},
                            {"start.tolerance", "0.0175"},
                            {"stop.ramp", "0.2"}})
    k.push_back(e);
  return k;
}

/// The emulated arm's config without `skip`, with `changes` after it.
ArmRigConfig Config(const std::string& skip = "", const Keys& changes = {}) {
  ArmRigConfig c;
  for (const auto& [key, value] : EmulatedArmKeys())
    if (key != skip) c.SetValue(key, value);
  for (const auto& [key, value] : changes) c.SetValue(key, value);
  return c;
}

TEST(ArmRigConfig, TheEmulatedArmsKeysMakeACompleteConfig) {
  const ArmRigConfig c = Config();
  const std::vector<std::string> p = c.Problems();
  EXPECT_TRUE(p.empty()) << All(p);
  // The keys landed where they belong.
  EXPECT_EQ(c.rig.can_uri, "slcan:/dev/pts/0?bitrate=1000000");
  EXPECT_EQ(c.joints[1].drive.node_id, 2);
  EXPECT_EQ(c.joints[0].limits.angle_min_rad, -1.8);
  EXPECT_EQ(c.joints[1].limits.angle_max_rad, 3.0);
  EXPECT_EQ(c.workspace.x_max_m, 0.38);
  EXPECT_EQ(c.workspace.sensor_age_s, 0.2);
  EXPECT_EQ(c.workspace.deadline_misses, 100);
  EXPECT_EQ(c.hand.sign, -1.0);
}

// The file itself: its rig keys (the rest are the controller's) are the ones written out above.
TEST(ArmRigConfig, TheEmulatedArmsRigFileIsThisConfig) {
  const char* source = std::getenv("FORCESYNC_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "run through ctest (it sets FORCESYNC_SOURCE_DIR)";
  ArmRigConfig from_file;
  int rig_keys = 0;
  for (const config::YamlItem& item : config::YamlConfigReader::ReadFile(
           (std::filesystem::path(source) / "examples/rigs/emulated_arm.yaml").string()))
    if (ArmRigConfig::IsKey(item.key)) {
      from_file.SetValue(item.key, item.value);
      ++rig_keys;
    } else {
      // The controller's: its period and the robust combination the emulated arm runs.
      EXPECT_TRUE(item.key.rfind("controller.", 0) == 0 || item.key.rfind("robust.", 0) == 0)
          << item.key << " (line " << item.line << ")";
    }
  EXPECT_EQ(rig_keys, static_cast<int>(EmulatedArmKeys().size()));
  const std::vector<std::string> p = from_file.Problems();
  EXPECT_TRUE(p.empty()) << All(p);
  const std::vector<config::KeyInfo> a = from_file.Keys(), b = Config().Keys();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].value, b[i].value) << a[i].key;
}

TEST(ArmRigConfig, AFreshConfigNamesEveryValueTheIntegratorMustGive) {
  const std::vector<std::string> p = ArmRigConfig{}.Problems();
  for (const char* key :
       {"can.uri is missing", "netft.address is missing", "joint1.epos2.encoder_lines is missing",
        "joint2.epos2.encoder_lines is missing", "joint1.epos2.quick_stop_deceleration is missing",
        "joint2.limits.velocity is missing", "joint1.limits.setpoint_rate is missing",
        "workspace.x_min is missing", "workspace.y_max is missing",
        "sensor_to_hand.sign is missing", "limits.sensor_age is missing"})
    EXPECT_TRUE(Mentions(p, key)) << key << " in\n" << All(p);
  // The wrist's keys an arm does not read are not asked for.
  EXPECT_FALSE(Mentions(p, "sensor_to_joint")) << All(p);
  EXPECT_FALSE(Mentions(p, "contact_lever_arm")) << All(p);
  EXPECT_FALSE(Mentions(p, "joint1.limits.sensor_age")) << All(p);
  // Node ids default to 1 and 2: no clash.
  EXPECT_FALSE(Mentions(p, "node_id")) << All(p);
}

TEST(ArmRigConfig, EachRequiredKeyLeftUnsetIsNamed) {
  for (const char* key : {"joint2.epos2.encoder_lines", "workspace.x_min", "sensor_to_hand.sign",
                          "limits.sensor_age", "joint1.limits.braking_deceleration", "can.uri"}) {
    const std::vector<std::string> p = Config(key).Problems();
    ASSERT_EQ(p.size(), 1u) << key << ":\n" << All(p);
    EXPECT_THAT(p[0], HasSubstr(std::string(key) + " is missing")) << key;
  }
}

TEST(ArmRigConfig, EqualNodeIdsAreRefusedNamingJoint2) {
  const std::vector<std::string> p = Config("", {{"joint2.epos2.node_id", "1"}}).Problems();
  EXPECT_TRUE(Mentions(p, "joint2.epos2.node_id = 1 is not allowed: it is joint1.epos2.node_id"))
      << All(p);
}

TEST(ArmRigConfig, ANodeIdThatIsTheMastersIsRefusedNamingTheJoint) {
  std::vector<std::string> p = Config("", {{"joint1.epos2.node_id", "127"}}).Problems();
  EXPECT_TRUE(Mentions(p, "joint1.epos2.node_id = 127 is not allowed: it is can.master_node_id"))
      << All(p);
  p = Config("", {{"can.master_node_id", "2"}}).Problems();
  EXPECT_TRUE(Mentions(p, "joint2.epos2.node_id = 2 is not allowed: it is can.master_node_id"))
      << All(p);
  EXPECT_FALSE(Mentions(p, "joint1.epos2.node_id")) << All(p);
}

TEST(ArmRigConfig, ABrakingDecelerationAboveTheDrivesQuickStopIsNamedWithItsJoint) {
  const std::vector<std::string> p =
      Config("", {{"joint2.limits.braking_deceleration", "40"}}).Problems();
  ASSERT_EQ(p.size(), 1u) << All(p);
  EXPECT_THAT(p[0], HasSubstr("joint2.limits.braking_deceleration = 40 rad/s^2 is above "
                              "joint2.epos2.quick_stop_deceleration = 30 rad/s^2"));
}

TEST(ArmRigConfig, TheWorkspacesLowEdgeMustBeBelowItsHighEdge) {
  std::vector<std::string> p = Config("", {{"workspace.x_min", "0.38"}}).Problems();
  ASSERT_EQ(p.size(), 1u) << All(p);
  EXPECT_THAT(p[0], HasSubstr("workspace.x_min = "));
  EXPECT_THAT(p[0], HasSubstr("is not below workspace.x_max"));
  p = Config("", {{"workspace.y_min", "0.2"}}).Problems();
  EXPECT_TRUE(Mentions(p, "is not below workspace.y_max")) << All(p);
}

TEST(ArmRigConfig, ABadMountingIsNamedAsTheSensorToHandsKey) {
  const std::vector<std::string> p = Config("", {{"sensor_to_hand.sign", "0.5"}}).Problems();
  EXPECT_TRUE(Mentions(p, "sensor_to_hand.sign = 0.5 is not allowed")) << All(p);
}

TEST(ArmRigConfig, AnUnknownKeyIsRefusedListingTheKnownOnes) {
  ArmRigConfig c;
  try {
    c.SetValue("joint3.epos2.node_id", "3");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, HasSubstr("unknown key 'joint3.epos2.node_id'; known keys: can.uri"));
    for (const char* k : {"joint1.epos2.node_id", "joint2.limits.velocity", "joints.mode",
                          "sensor_to_hand.in_plane", "workspace.x_min", "limits.sensor_age"})
      EXPECT_THAT(m, HasSubstr(k));
  }
  // The wrist's keys an arm does not have.
  EXPECT_FALSE(ArmRigConfig::IsKey("epos2.node_id"));
  EXPECT_FALSE(ArmRigConfig::IsKey("sensor_to_joint.sign"));
  EXPECT_FALSE(ArmRigConfig::IsKey("joint1.limits.sensor_age"));
  EXPECT_TRUE(ArmRigConfig::IsKey("joint1.limits.drive_feedback_age"));
  // A bad value names the arm's key, not the wrist's.
  try {
    c.SetValue("joint2.epos2.node_id", "200");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("joint2.epos2.node_id"));
  }
  EXPECT_EQ(c.joints[1].drive.node_id, 2);  // unchanged
}

TEST(ArmRigConfig, JointsModeSetsBothDrives) {
  ArmRigConfig c = Config();
  EXPECT_EQ(c.mode, epos2::Epos2Mode::kCurrent);
  EXPECT_EQ(c.Drive(0).mode, epos2::Epos2Mode::kCurrent);
  c.SetValue("joints.mode", "position");
  EXPECT_EQ(c.Drive(0).mode, epos2::Epos2Mode::kPosition);
  EXPECT_EQ(c.Drive(1).mode, epos2::Epos2Mode::kPosition);
  EXPECT_EQ(c.Drive(1).node_id, 2);
  try {
    c.SetValue("joints.mode", "velocity");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("joints.mode"));
    EXPECT_THAT(e.what(), HasSubstr("current"));
    EXPECT_THAT(e.what(), HasSubstr("position"));
  }
  EXPECT_EQ(c.mode, epos2::Epos2Mode::kPosition);
  const std::vector<config::KeyInfo> keys = c.Keys();
  const auto mode = std::find_if(keys.begin(), keys.end(),
                                 [](const config::KeyInfo& k) { return k.key == "joints.mode"; });
  ASSERT_NE(mode, keys.end());
  EXPECT_EQ(mode->value, "position");
}

TEST(ArmRigConfig, MechanicsAreMadeOnlyFromAConfigWithoutProblems) {
  try {
    Config("workspace.x_min").Mechanics();
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("the arm's rig configuration is incomplete or wrong:"));
    EXPECT_THAT(e.what(), HasSubstr("workspace.x_min is missing"));
  }
  const std::unique_ptr<ArmMechanics> m = Config().Mechanics();
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(m->joints().size(), 2u);
  EXPECT_EQ(m->joints()[0].drive.node_id, 1);
  EXPECT_EQ(m->joints()[1].drive.mode, epos2::Epos2Mode::kCurrent);
  EXPECT_EQ(m->joints()[1].limits.angle_min_rad, 0.6);
  EXPECT_DOUBLE_EQ(m->train(1).TorquePerAmpere(), 0.8 * 50 * 0.0259);
  EXPECT_EQ(m->supervisor().workspace().y_max_m, 0.1);
}

}  // namespace
}  // namespace forcesync::hardware::rig
