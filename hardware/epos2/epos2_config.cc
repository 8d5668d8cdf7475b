#include "hardware/epos2/epos2_config.h"

#include <sstream>
#include <stdexcept>

namespace forcesync::hardware::epos2 {

namespace {
std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

std::vector<std::string> Problems(const Epos2Config& c) {
  std::vector<std::string> p = Problems(c.units);
  if (c.node_id < 1 || c.node_id > 127)
    p.push_back("node_id = " + std::to_string(c.node_id) +
                " is not allowed; it must be in 1 .. 127");
  switch (c.mode) {
    case Epos2Mode::kProfilePosition:
    case Epos2Mode::kPosition:
    case Epos2Mode::kVelocity:
    case Epos2Mode::kCurrent:
      break;
    default:
      p.push_back("mode = " + std::to_string(static_cast<int>(c.mode)) +
                  " is not allowed; it must be 1 (profile position), -1 (position), -2 (velocity) "
                  "or -3 (current)");
  }
  if (!(c.continuous_current_limit_a > 0 && c.continuous_current_limit_a <= 65.535))
    p.push_back("continuous_current_limit_a = " + Num(c.continuous_current_limit_a) +
                " is not allowed; it must be in (0, 65.535] A (0x6410:01 holds mA in 16 bits)");
  if (!(c.output_current_limit_a >= c.continuous_current_limit_a &&
        c.output_current_limit_a <= 2 * c.continuous_current_limit_a &&
        c.output_current_limit_a <= 65.535))
    p.push_back("output_current_limit_a = " + Num(c.output_current_limit_a) +
                " is not allowed; the EPOS2 needs continuous_current_limit_a (" +
                Num(c.continuous_current_limit_a) +
                ") <= it <= 2 x continuous_current_limit_a, and <= 65.535 A");
  if (!(c.max_following_error_rad > 0))
    p.push_back("max_following_error_rad = " + Num(c.max_following_error_rad) +
                " is not allowed; it must be > 0");
  if (!(c.max_velocity_rad_s > 0))
    p.push_back("max_velocity_rad_s = " + Num(c.max_velocity_rad_s) +
                " is not allowed; it must be > 0");
  if (!(c.profile_velocity_rad_s > 0 && c.profile_velocity_rad_s <= c.max_velocity_rad_s))
    p.push_back("profile_velocity_rad_s = " + Num(c.profile_velocity_rad_s) +
                " is not allowed; it must be in (0, max_velocity_rad_s = " +
                Num(c.max_velocity_rad_s) + "]");
  if (!(c.profile_acceleration_rad_s2 > 0))
    p.push_back("profile_acceleration_rad_s2 = " + Num(c.profile_acceleration_rad_s2) +
                " is not allowed; it must be > 0");
  if (!(c.profile_deceleration_rad_s2 > 0))
    p.push_back("profile_deceleration_rad_s2 = " + Num(c.profile_deceleration_rad_s2) +
                " is not allowed; it must be > 0");
  if (!(c.quick_stop_deceleration_rad_s2 > 0))
    p.push_back("quick_stop_deceleration_rad_s2 = " + Num(c.quick_stop_deceleration_rad_s2) +
                " is not allowed; it must be > 0");
  if (c.drive_heartbeat_period.count() < 1 || c.drive_heartbeat_period.count() > 65535)
    p.push_back("drive_heartbeat_period = " + std::to_string(c.drive_heartbeat_period.count()) +
                " ms is not allowed; it must be in 1 .. 65535 ms (0x1017)");
  if (c.drive_heartbeat_timeout <= c.drive_heartbeat_period)
    p.push_back("drive_heartbeat_timeout = " + std::to_string(c.drive_heartbeat_timeout.count()) +
                " ms is not allowed; it must exceed drive_heartbeat_period (" +
                std::to_string(c.drive_heartbeat_period.count()) + " ms)");
  if (c.master_heartbeat_timeout.count() < 1 || c.master_heartbeat_timeout.count() > 65535)
    p.push_back("master_heartbeat_timeout = " + std::to_string(c.master_heartbeat_timeout.count()) +
                " ms is not allowed; it must be in 1 .. 65535 ms (0x1016:01)");
  if (c.status_every_n_syncs < 1 || c.status_every_n_syncs > 240)
    p.push_back("status_every_n_syncs = " + std::to_string(c.status_every_n_syncs) +
                " is not allowed; it must be in 1 .. 240");
  if (c.startup_sync_period < std::chrono::microseconds(100) ||
      c.startup_sync_period > std::chrono::microseconds(100000))
    p.push_back("startup_sync_period = " + std::to_string(c.startup_sync_period.count()) +
                " us is not allowed; it must be in 100 .. 100000 us");
  if (c.state_transition_timeout.count() < 1 || c.state_transition_timeout.count() > 60000)
    p.push_back("state_transition_timeout = " + std::to_string(c.state_transition_timeout.count()) +
                " ms is not allowed; it must be in 1 .. 60000 ms");
  if (c.boot_timeout.count() < 1 || c.boot_timeout.count() > 60000)
    p.push_back("boot_timeout = " + std::to_string(c.boot_timeout.count()) +
                " ms is not allowed; it must be in 1 .. 60000 ms");
  return p;
}

void Validate(const Epos2Config& config) {
  const auto p = Problems(config);
  if (p.empty()) return;
  std::string all = "Epos2Config:";
  for (const auto& s : p) all += "\n  " + s;
  throw std::invalid_argument(all);
}

}  // namespace forcesync::hardware::epos2
