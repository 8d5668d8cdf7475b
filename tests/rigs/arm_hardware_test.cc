// rigs::ArmHardware: the arm's robot as `forcesync hardware --rig arm` sets it up. Both shipped
// rig files of the arm — the emulator's and the template for a real arm — are complete: every key
// is the robot's or the controller's, and the robot's setup, given the controller, has no
// problem (what docs/running_on_the_robot.md §9 says of them). The world's keys are the simulated
// world's only.

#include "rigs/arm_hardware.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "config/yaml_config_reader.h"
#include "diagrams/arm_config.h"

namespace forcesync::rigs {
namespace {

std::string Joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

void ExpectComplete(const std::string& file) {
  const char* source = std::getenv("FORCESYNC_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "run through ctest (it sets FORCESYNC_SOURCE_DIR)";
  const ArmHardware hardware;
  std::unique_ptr<study::HardwareSetup> setup = hardware.NewSetup();
  diagrams::ArmConfig controller;
  int robot_keys = 0;
  for (const config::YamlItem& item :
       config::YamlConfigReader::ReadFile((std::filesystem::path(source) / file).string())) {
    if (setup->HasKey(item.key)) {
      setup->SetValue(item.key, item.value);
      ++robot_keys;
    } else {
      EXPECT_NO_THROW(controller.SetValue(item.key, item.value))
          << file << ":" << item.line << ": " << item.key << " is neither a robot key nor one of "
          << "the arm's";
      EXPECT_FALSE(hardware.IsWorldKey(item.key))
          << file << ":" << item.line << ": " << item.key << " is the simulated world's only";
    }
  }
  EXPECT_GT(robot_keys, 50);
  controller.Validate();
  const std::vector<std::string> problems = setup->Problems(controller);
  EXPECT_TRUE(problems.empty()) << file << ":\n" << Joined(problems);
}

TEST(ArmHardwareTest, TheEmulatedArmsRigFileIsComplete) {
  ExpectComplete("examples/rigs/emulated_arm.yaml");
}

TEST(ArmHardwareTest, TheRealArmTemplateIsComplete) {
  ExpectComplete("examples/rigs/two_joint_arm.yaml");
}

TEST(ArmHardwareTest, OnlyTheSimulatedWorldsKeysAreTheWorlds) {
  const ArmHardware hardware;
  for (const char* key : {"human.k_h", "sensor.noise", "integrator.method", "arm.backend"})
    EXPECT_TRUE(hardware.IsWorldKey(key)) << key;
  // The controller's model of the arm (its inverse kinematics, the rig's forward kinematics) and
  // its start pose are not the world's.
  for (const char* key :
       {"arm.l1", "arm.l2", "arm.q1", "arm.q2", "impedance.c_d", "robust.inner_sigma"})
    EXPECT_FALSE(hardware.IsWorldKey(key)) << key;
}

}  // namespace
}  // namespace forcesync::rigs
