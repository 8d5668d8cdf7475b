#include "hardware/epos2/epos2_startup_sequence.h"

#include <cmath>

#include "hardware/epos2/epos2_objects.h"
#include "hardware/epos2/epos2_pdo_layout.h"

namespace forcesync::hardware::epos2 {

std::vector<canopen::SdoWriteStep> Epos2StartupWrites(const Epos2Config& c,
                                                      std::uint8_t master_node_id) {
  std::vector<canopen::SdoWriteStep> w = Epos2ConfigurationWrites(c, master_node_id);
  for (auto& step : Epos2PdoWrites(c)) w.push_back(std::move(step));
  return w;
}

std::vector<canopen::SdoWriteStep> Epos2PdoWrites(const Epos2Config& c) {
  Validate(c);
  std::vector<canopen::SdoWriteStep> w;
  const Epos2PdoLayout layout(c.node_id, c.mode, c.status_every_n_syncs);
  for (const auto& pdo : layout.all())
    for (auto& step : canopen::PdoConfigurationSteps(pdo)) w.push_back(std::move(step));
  return w;
}

std::vector<canopen::SdoWriteStep> Epos2ConfigurationWrites(const Epos2Config& c,
                                                            std::uint8_t master_node_id) {
  Validate(c);
  const Epos2Units u(c.units);
  std::vector<canopen::SdoWriteStep> w;
  w.push_back({object::kControlword, 0x0000, 2, "controlword: disable voltage while configuring"});
  w.push_back({object::kModesOfOperation, static_cast<std::int8_t>(c.mode), 1,
               "modes of operation: " + std::string(Epos2ModeName(c.mode))});
  w.push_back({object::kContinuousCurrentLimit, std::llround(c.continuous_current_limit_a * 1000.0),
               2, "motor data: continuous current limit [mA]"});
  w.push_back({object::kOutputCurrentLimit, std::llround(c.output_current_limit_a * 1000.0), 2,
               "motor data: output current limit [mA]"});
  w.push_back({object::kMaxSpeedInCurrentMode, u.SpeedMagnitudeToRpm(c.max_velocity_rad_s), 4,
               "motor data: max speed in current mode [rpm]"});
  w.push_back({object::kMaxProfileVelocity, u.SpeedMagnitudeToRpm(c.max_velocity_rad_s), 4,
               "max profile velocity [rpm]"});
  w.push_back({object::kMaxFollowingError, u.AngleMagnitudeToCounts(c.max_following_error_rad), 4,
               "max following error [qc]"});
  w.push_back({object::kProfileVelocity, u.SpeedMagnitudeToRpm(c.profile_velocity_rad_s), 4,
               "profile velocity [rpm]"});
  w.push_back({object::kProfileAcceleration,
               u.AccelerationToRpmPerSecond(c.profile_acceleration_rad_s2), 4,
               "profile acceleration [rpm/s]"});
  w.push_back({object::kProfileDeceleration,
               u.AccelerationToRpmPerSecond(c.profile_deceleration_rad_s2), 4,
               "profile deceleration [rpm/s]"});
  w.push_back({object::kQuickStopDeceleration,
               u.AccelerationToRpmPerSecond(c.quick_stop_deceleration_rad_s2), 4,
               "quick stop deceleration [rpm/s]"});
  w.push_back({object::kMotionProfileType, 0, 2, "motion profile type: trapezoidal"});
  w.push_back({object::kProducerHeartbeatTime, c.drive_heartbeat_period.count(), 2,
               "producer heartbeat time [ms]: the drive's heartbeat"});
  w.push_back({object::kConsumerHeartbeatTime,
               (std::int64_t{master_node_id} << 16) | c.master_heartbeat_timeout.count(), 4,
               "consumer heartbeat time: fault if the master's heartbeat stops"});
  w.push_back({object::kCobIdSync, 0x80, 4, "COB-ID SYNC"});
  return w;
}

}  // namespace forcesync::hardware::epos2
