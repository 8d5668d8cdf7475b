#include "emulation/arm_emulator_config.h"

#include <gtest/gtest.h>

#include <string>

#include "study/usage_error.h"
#include "tests/support/key_refusal.h"

namespace forcesync::emulation {
namespace {

using test::KeyRefusal;

TEST(ArmEmulatorConfigTest, TheJointsNodesAndTheArmsKeysInOneConfig) {
  ArmEmulatorConfig c;
  EXPECT_EQ(c.joints[0].node_id, 1);
  EXPECT_EQ(c.joints[1].node_id, 2);
  EXPECT_EQ(c.frame, ArmSensorFrame::kLink2);
  EXPECT_NEAR(c.joints[0].TorquePerAmpere(), 0.8 * 50 * 0.0259, 1e-15);
  c.SetValue("joint2.node_id", "5");
  c.SetValue("joint1.gear_ratio", "100");
  c.SetValue("joint2.current_limit", "3");
  c.SetValue("netft.frame", "task");
  c.SetValue("world.start", "boot");
  c.SetValue("human.k_h", "250");
  c.Validate();
  EXPECT_EQ(c.joints[1].node_id, 5);
  EXPECT_EQ(c.UnitConfig(0).gear_ratio, 100.0);
  EXPECT_EQ(c.joints[1].current_limit, 3.0);
  EXPECT_EQ(c.frame, ArmSensorFrame::kTask);
  EXPECT_EQ(c.world_start, WorldStart::kBoot);
  EXPECT_EQ(c.arm.loop.human.k_h, 250.0);
  bool found = false;
  for (const config::KeyInfo& k : c.EmulatorKeys()) found = found || k.key == "joint1.node_id";
  EXPECT_TRUE(found);
}

TEST(ArmEmulatorConfigTest, BadValuesAreRefusedNamingTheKey) {
  const ArmEmulatorConfig c;
  EXPECT_NE(KeyRefusal(c, "joint1.node_id", "0").find("joint1.node_id"), std::string::npos);
  EXPECT_NE(KeyRefusal(c, "joint2.node_id", "1").find("distinct"), std::string::npos);
  EXPECT_NE(KeyRefusal(c, "joint1.efficiency", "1.5").find("joint1.efficiency"), std::string::npos);
  EXPECT_NE(KeyRefusal(c, "netft.frame", "tool").find("netft.frame"), std::string::npos);
  const std::string unknown = KeyRefusal(c, "joint3.node_id", "3");
  EXPECT_NE(unknown.find("unknown key 'joint3.node_id'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("joint1.node_id"), std::string::npos) << unknown;
  EXPECT_NE(KeyRefusal(c, "epos2.node_id", "3").find("unknown key 'epos2.node_id'"),
            std::string::npos);
}

TEST(ArmEmulatorConfigTest, ResolveNamesWhereTheKeyWasSet) {
  config::ConfigRequest request;
  request.sets = {"joint1.node_id=2"};
  try {
    ResolveArmEmulatorConfig(request);
    FAIL() << "accepted two nodes with id 2";
  } catch (const study::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("distinct"), std::string::npos) << e.what();
  }
  request.sets = {"joint1.node_id=3"};
  EXPECT_EQ(ResolveArmEmulatorConfig(request).joints[0].node_id, 3);
}

}  // namespace
}  // namespace forcesync::emulation
