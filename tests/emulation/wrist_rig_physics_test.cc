#include "emulation/wrist_rig_physics.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace forcesync::emulation {
namespace {

using devices::DriveDemand;

// The hand drags the powerless joint for 0.5 s: the box reads the mapped sensor torque, the
// live values are the state's, the log lines carry the wrist's fields.
TEST(WristRigPhysicsTest, TheWristsJointSensorLogAndLiveFields) {
  const diagrams::WristConfig config;
  const NetFtAxisMapping mapping(NetFtAxisMapping::Axis::kFy, -1.0, 0.1);
  WristRigPhysics wrist(config, mapping);
  EXPECT_EQ(wrist.joints(), 1);
  EXPECT_THROW(wrist.joint(1), std::out_of_range);
  wrist.Start();
  for (int k = 0; k < 500; ++k) wrist.joint(0).Step({DriveDemand::Kind::kPowerOff, 0.0}, 1e-3);
  const SimulatedWristPhysics::State& s = wrist.wrist().state();
  ASSERT_GT(std::abs(s.sensor_torque), 1e-3);
  EXPECT_NEAR(wrist.time(), 0.5, 1e-12);
  EXPECT_EQ(wrist.SensorWrench().force_N, mapping.WrenchOf(s.sensor_torque).force_N);
  EXPECT_EQ(wrist.joint(0).Measure().position_rad, s.angle);

  ASSERT_EQ(wrist.live_fields().size(), 8u);
  EXPECT_EQ(wrist.live_fields()[0].name, "theta");
  std::vector<double> values(8);
  wrist.LiveValues(values);
  EXPECT_EQ(values[0], s.angle);
  EXPECT_EQ(values[2], s.sensor_torque);

  char* data = nullptr;
  std::size_t size = 0;
  std::FILE* stream = open_memstream(&data, &size);
  {
    EmulatorEventLog log(stream, std::chrono::steady_clock::now());
    {
      EmulatorEventLog::Line line(log, std::chrono::steady_clock::now(), "world", "state");
      wrist.LogState(line);
    }
    {
      EmulatorEventLog::Line line(log, std::chrono::steady_clock::now(), "netft", "rdt-records");
      wrist.LogSensorAxes(line);
    }
    log.Flush();
  }
  std::fclose(stream);
  const std::string text(data, size);
  std::free(data);
  const std::size_t newline = text.find('\n');
  const nlohmann::json state = nlohmann::json::parse(text.substr(0, newline));
  const nlohmann::json records = nlohmann::json::parse(text.substr(newline + 1));
  for (const char* key : {"theta", "thetadot", "tau", "tau_true", "theta_h", "current", "voltage",
                          "demand", "setpoint"})
    EXPECT_TRUE(state.contains(key)) << key;
  EXPECT_EQ(state["demand"], "power-off");
  EXPECT_NEAR(records["fy"].get<double>(), mapping.WrenchOf(s.sensor_torque).force_N[1], 1e-6);
}

}  // namespace
}  // namespace forcesync::emulation
