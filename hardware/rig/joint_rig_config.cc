#include "hardware/rig/joint_rig_config.h"

#include <arpa/inet.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <stdexcept>

#include "hardware/can/can_uri.h"

namespace forcesync::hardware::rig {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Number(double v) {
  if (std::isnan(v)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.12g", v);
  return buffer;
}

double ParseNumber(std::string_view key, std::string_view text) {
  double v = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v))
    throw std::invalid_argument(std::string(key) + ": \"" + std::string(text) +
                                "\" is not a finite number");
  return v;
}

long ParseWhole(std::string_view key, std::string_view text, long lo, long hi) {
  const double v = ParseNumber(key, text);
  if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
    throw std::invalid_argument(std::string(key) + " = " + std::string(text) +
                                " is not allowed: a whole number in " + std::to_string(lo) +
                                " .. " + std::to_string(hi));
  return static_cast<long>(v);
}

bool ParseBool(std::string_view key, std::string_view text) {
  if (text == "true" || text == "yes" || text == "on" || text == "1") return true;
  if (text == "false" || text == "no" || text == "off" || text == "0") return false;
  throw std::invalid_argument(std::string(key) + ": \"" + std::string(text) +
                              "\" is not allowed: true | false");
}

// A time key in seconds that the device holds in whole milliseconds.
std::chrono::milliseconds ParseMilliseconds(std::string_view key, std::string_view text, long lo_ms,
                                            long hi_ms) {
  const double s = ParseNumber(key, text);
  const double ms = s * 1000.0;
  if (std::abs(ms - std::round(ms)) > 1e-6 || std::round(ms) < lo_ms || std::round(ms) > hi_ms)
    throw std::invalid_argument(std::string(key) + " = " + std::string(text) +
                                " s is not allowed: a whole number of milliseconds in " +
                                Number(lo_ms / 1000.0) + " .. " + Number(hi_ms / 1000.0) + " s");
  return std::chrono::milliseconds(static_cast<long>(std::round(ms)));
}

std::string Seconds(std::chrono::milliseconds ms) { return Number(ms.count() / 1000.0); }

// Why `host` (numeric IPv4) cannot be one device's own address, or "" if it can: a datagram sent
// there would reach every host, a group, or none. Decided from the address alone, before any
// socket exists.
std::string NotADeviceAddress(const std::string& host) {
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1) return "";  // SetValue refused it already
  const std::uint32_t v = ntohl(a.s_addr);
  if ((v >> 24) == 0)
    return "an unspecified address (0.0.0.0/8: \"this host\", valid only as a source)";
  if (v == 0xFFFFFFFFu) return "the broadcast address (255.255.255.255: every host on the link)";
  if ((v >> 28) == 0xE) return "a multicast address (224.0.0.0/4: a group of hosts)";
  if ((v >> 28) == 0xF) return "a reserved address (240.0.0.0/4)";
  return "";
}

struct Entry {
  const char* key;
  const char* help;
  bool required;
  std::function<void(JointRigConfig&, std::string_view key, std::string_view value)> set;
  std::function<std::string(const JointRigConfig&)> get;
};

#define NUMBER_KEY(KEY, HELP, REQUIRED, FIELD)                          \
  Entry {                                                               \
    KEY, HELP, REQUIRED,                                                \
        [](JointRigConfig& c, std::string_view k, std::string_view v) { \
          c.FIELD = ParseNumber(k, v);                                  \
        },                                                              \
        [](const JointRigConfig& c) { return Number(c.FIELD); }         \
  }

const std::vector<Entry>& Table() {
  static const std::vector<Entry> table = {
      {"can.uri",
       "the CAN bus: socketcan:IFACE | slcan:DEVICE[?bitrate=N] | cannelloni:HOST:PORT[?local=L]",
       true,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         try {
           can::ParseCanUri(v);
         } catch (const std::invalid_argument& e) {
           throw std::invalid_argument(std::string(k) + ": " + e.what());
         }
         c.can_uri = std::string(v);
       },
       [](const JointRigConfig& c) { return c.can_uri; }},
      {"can.master_node_id", "the master's own node id (its heartbeat is 0x700 + it), 1..127",
       false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.master_node_id = static_cast<std::uint8_t>(ParseWhole(k, v, 1, 127));
       },
       [](const JointRigConfig& c) { return std::to_string(c.master_node_id); }},
      {"can.master_heartbeat_period", "the master's heartbeat period [s] (whole ms)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.master_heartbeat_period = ParseMilliseconds(k, v, 1, 65535);
       },
       [](const JointRigConfig& c) { return Seconds(c.master_heartbeat_period); }},
      {"can.sdo_timeout", "timeout of each SDO confirmation at start-up [s] (whole ms)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.sdo_timeout = ParseMilliseconds(k, v, 1, 60000);
       },
       [](const JointRigConfig& c) { return Seconds(c.sdo_timeout); }},

      {"epos2.node_id", "the EPOS2's node id (its DIP switches), 1..127", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.drive.node_id = static_cast<std::uint8_t>(ParseWhole(k, v, 1, 127));
       },
       [](const JointRigConfig& c) { return std::to_string(c.drive.node_id); }},
      {"epos2.encoder_lines", "encoder lines per MOTOR revolution (0x2210:01; 4 qc per line)", true,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.drive.units.encoder_lines_per_revolution = ParseWhole(k, v, 16, 2500000);
       },
       [](const JointRigConfig& c) {
         return c.drive.units.encoder_lines_per_revolution > 0
                    ? std::to_string(c.drive.units.encoder_lines_per_revolution)
                    : std::string();
       }},
      NUMBER_KEY("epos2.gear_ratio", "motor revolutions per joint revolution (the transmission)",
                 true, drive.units.gear_ratio),
      NUMBER_KEY("epos2.torque_constant", "motor torque constant k_t [N m/A]", true,
                 drive.units.torque_constant_nm_per_a),
      NUMBER_KEY("epos2.gear_efficiency", "transmission efficiency (0, 1]", true,
                 drive.units.gear_efficiency),
      {"epos2.invert_direction", "true if a positive joint angle is a negative motor angle", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.drive.units.invert_direction = ParseBool(k, v);
       },
       [](const JointRigConfig& c) {
         return std::string(c.drive.units.invert_direction ? "true" : "false");
       }},
      NUMBER_KEY("epos2.continuous_current_limit",
                 "the drive's continuous current limit 0x6410:01 [A]", true,
                 drive.continuous_current_limit_a),
      NUMBER_KEY("epos2.output_current_limit",
                 "the drive's peak current limit 0x6410:02 [A] (<= 2 x continuous)", true,
                 drive.output_current_limit_a),
      NUMBER_KEY("epos2.max_following_error",
                 "position modes: the drive faults beyond it 0x6065 [rad]", true,
                 drive.max_following_error_rad),
      NUMBER_KEY("epos2.max_velocity", "the drive's velocity limit 0x607F [rad/s, joint]", true,
                 drive.max_velocity_rad_s),
      NUMBER_KEY("epos2.quick_stop_deceleration", "quick stop ramp 0x6085 [rad/s^2, joint]", true,
                 drive.quick_stop_deceleration_rad_s2),
      NUMBER_KEY("epos2.profile_velocity", "profile moves 0x6081 [rad/s]; unset = max_velocity / 2",
                 false, drive.profile_velocity_rad_s),
      NUMBER_KEY("epos2.profile_acceleration", "profile moves 0x6083 [rad/s^2]", false,
                 drive.profile_acceleration_rad_s2),
      NUMBER_KEY("epos2.profile_deceleration", "profile moves 0x6084 [rad/s^2]", false,
                 drive.profile_deceleration_rad_s2),
      {"epos2.heartbeat_period", "the drive's heartbeat 0x1017 [s] (whole ms)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.drive.drive_heartbeat_period = ParseMilliseconds(k, v, 1, 65535);
       },
       [](const JointRigConfig& c) { return Seconds(c.drive.drive_heartbeat_period); }},
      {"epos2.heartbeat_timeout", "the master reports the drive lost after this [s] (whole ms)",
       false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.drive.drive_heartbeat_timeout = ParseMilliseconds(k, v, 1, 65535);
       },
       [](const JointRigConfig& c) { return Seconds(c.drive.drive_heartbeat_timeout); }},
      {"epos2.master_heartbeat_timeout",
       "the drive faults when the master's heartbeat stops this long 0x1016 [s] (whole ms)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.drive.master_heartbeat_timeout = ParseMilliseconds(k, v, 1, 65535);
       },
       [](const JointRigConfig& c) { return Seconds(c.drive.master_heartbeat_timeout); }},
      {"epos2.status_every_n_syncs", "TPDO2 (statusword, current) every n-th SYNC, 1..240", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.drive.status_every_n_syncs = static_cast<std::uint8_t>(ParseWhole(k, v, 1, 240));
       },
       [](const JointRigConfig& c) { return std::to_string(c.drive.status_every_n_syncs); }},
      {"epos2.state_transition_timeout", "longest 402 state change [s] (whole ms)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.drive.state_transition_timeout = ParseMilliseconds(k, v, 1, 60000);
       },
       [](const JointRigConfig& c) { return Seconds(c.drive.state_transition_timeout); }},
      {"epos2.boot_timeout", "longest wait for the boot-up after NMT reset [s] (whole ms)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.drive.boot_timeout = ParseMilliseconds(k, v, 1, 60000);
       },
       [](const JointRigConfig& c) { return Seconds(c.drive.boot_timeout); }},

      {"netft.address", "the Net F/T box's numeric IPv4 address", true,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         in_addr a{};
         const std::string text(v);
         if (inet_pton(AF_INET, text.c_str(), &a) != 1)
           throw std::invalid_argument(std::string(k) + ": \"" + text +
                                       "\" is not a numeric IPv4 address (a.b.c.d)");
         c.netft_address = text;
       },
       [](const JointRigConfig& c) { return c.netft_address; }},
      {"netft.port", "the box's RDT port (49152)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.netft_port = static_cast<std::uint16_t>(ParseWhole(k, v, 1, 65535));
       },
       [](const JointRigConfig& c) { return std::to_string(c.netft_port); }},
      {"netft.local_port", "our UDP port (0: any free one)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.netft_local_port = static_cast<std::uint16_t>(ParseWhole(k, v, 0, 65535));
       },
       [](const JointRigConfig& c) { return std::to_string(c.netft_local_port); }},
      NUMBER_KEY("netft.counts_per_force", "calibration: counts per N (the box's cfgcpf)", false,
                 counts_per_force),
      NUMBER_KEY("netft.counts_per_torque", "calibration: counts per N m (the box's cfgcpt)", false,
                 counts_per_torque),
      NUMBER_KEY("netft.start_timeout", "longest wait for the first record [s]", false,
                 netft_start_timeout_s),

      {"sensor_to_joint.axis", "the sensor axis parallel to the joint axis: x | y | z", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         try {
           c.mapping.axis = world::ParseSensorAxis(v);
         } catch (const std::invalid_argument& e) {
           throw std::invalid_argument(std::string(k) + ": " + e.what());
         }
       },
       [](const JointRigConfig& c) { return std::string(world::SensorAxisName(c.mapping.axis)); }},
      NUMBER_KEY("sensor_to_joint.sign",
                 "+1 | -1: the sign that makes tau the torque the joint applies to the hand", true,
                 mapping.sign),
      NUMBER_KEY("sensor_to_joint.lever_arm", "distance joint axis -> sensor origin [m]", false,
                 mapping.lever_arm_m),
      {"sensor_to_joint.lever_direction",
       "the sensor axis from the joint axis to the sensor origin (perpendicular to axis)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         try {
           c.mapping.lever_direction = world::ParseSensorAxis(v);
         } catch (const std::invalid_argument& e) {
           throw std::invalid_argument(std::string(k) + ": " + e.what());
         }
       },
       [](const JointRigConfig& c) {
         return std::string(world::SensorAxisName(c.mapping.lever_direction));
       }},

      NUMBER_KEY("tare.duration", "the joint is held still this long for the tare [s]", false,
                 tare_duration_s),
      {"tare.when",
       "enabled (the drive holds the joint) | disabled (before enabling, joint at rest)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         if (v == "enabled")
           c.tare_when = JointRigConfig::TareWhen::kEnabled;
         else if (v == "disabled")
           c.tare_when = JointRigConfig::TareWhen::kDisabled;
         else
           throw std::invalid_argument(std::string(k) + ": \"" + std::string(v) +
                                       "\" is not allowed: enabled | disabled");
       },
       [](const JointRigConfig& c) {
         return std::string(c.tare_when == JointRigConfig::TareWhen::kEnabled ? "enabled"
                                                                              : "disabled");
       }},
      NUMBER_KEY("tare.max_force", "largest force offset accepted at the tare [N]", false,
                 tare.max_force_n),
      NUMBER_KEY("tare.max_torque", "largest torque offset accepted at the tare [N m]", false,
                 tare.max_torque_nm),
      NUMBER_KEY("tare.max_spread", "largest spread of any axis during the tare [N or N m]", false,
                 tare.max_spread),
      {"tare.min_samples", "records the tare needs", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.tare.min_samples = ParseWhole(k, v, 1, 10000000);
       },
       [](const JointRigConfig& c) { return std::to_string(c.tare.min_samples); }},
      NUMBER_KEY("tare.max_velocity", "largest |joint velocity| during the tare [rad/s]", false,
                 tare_max_velocity_rad_s),

      NUMBER_KEY("limits.angle_min", "lowest joint angle [rad]", true, limits.angle_min_rad),
      NUMBER_KEY("limits.angle_max", "highest joint angle [rad]", true, limits.angle_max_rad),
      NUMBER_KEY("limits.velocity", "|joint velocity| limit [rad/s]", true, limits.velocity_rad_s),
      NUMBER_KEY("limits.braking_deceleration",
                 "deceleration of a quick stop, for the braking distance [rad/s^2]", true,
                 limits.braking_deceleration_rad_s2),
      NUMBER_KEY("limits.current", "|motor current| limit [A]", true, limits.current_a),
      NUMBER_KEY("limits.contact_force",
                 "|F| limit at the sensor [N] (ISO/TS 15066 hands and fingers, quasi-static)",
                 false, limits.contact_force_n),
      NUMBER_KEY("limits.contact_lever_arm",
                 "smallest distance from the joint axis at which the hand touches the link [m]",
                 true, limits.contact_lever_arm_m),
      NUMBER_KEY("limits.external_torque",
                 "|tau| limit [N m]; unset = contact_force x contact_lever_arm", false,
                 limits.external_torque_nm),
      NUMBER_KEY("limits.setpoint_rate",
                 "|d setpoint/dt| limit [rad/s | rad/s^2 | A/s by drive.mode]", true,
                 limits.setpoint_rate),
      NUMBER_KEY("limits.sensor_age", "oldest force/torque record the controller may use [s]", true,
                 limits.sensor_age_s),
      NUMBER_KEY("limits.drive_feedback_age", "oldest drive position/velocity feedback [s]", false,
                 limits.drive_feedback_age_s),
      {"limits.deadline_misses", "consecutive missed deadlines that end the run", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.limits.deadline_misses = static_cast<int>(ParseWhole(k, v, 1, 1000000));
       },
       [](const JointRigConfig& c) { return std::to_string(c.limits.deadline_misses); }},

      {"realtime.pacing", "clock (absolute deadlines) | sync (wait for the drive's SYNC answer)",
       false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         if (v == "clock")
           c.pacing = RigPacing::kClock;
         else if (v == "sync")
           c.pacing = RigPacing::kSync;
         else
           throw std::invalid_argument(std::string(k) + ": \"" + std::string(v) +
                                       "\" is not allowed: clock | sync");
       },
       [](const JointRigConfig& c) { return std::string(RigPacingName(c.pacing)); }},
      {"realtime.priority", "SCHED_FIFO priority 1..99 (0: do not ask)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.realtime.fifo_priority = static_cast<int>(ParseWhole(k, v, 0, 99));
       },
       [](const JointRigConfig& c) { return std::to_string(c.realtime.fifo_priority); }},
      {"realtime.cpu", "pin the loop to this CPU (-1: do not pin)", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.realtime.cpu = static_cast<int>(ParseWhole(k, v, -1, 1023));
       },
       [](const JointRigConfig& c) { return std::to_string(c.realtime.cpu); }},
      {"realtime.lock_memory", "mlockall: true | false", false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.realtime.lock_memory = ParseBool(k, v);
       },
       [](const JointRigConfig& c) {
         return std::string(c.realtime.lock_memory ? "true" : "false");
       }},
      {"realtime.require", "a refused privilege stops the run before it starts: true | false",
       false,
       [](JointRigConfig& c, std::string_view k, std::string_view v) {
         c.require_realtime = ParseBool(k, v);
       },
       [](const JointRigConfig& c) { return std::string(c.require_realtime ? "true" : "false"); }},
      NUMBER_KEY("realtime.sync_timeout", "sync pacing: longest wait for the drive's answer [s]",
                 false, sync_timeout_s),

      NUMBER_KEY("start.tolerance",
                 "velocity/current mode: allowed distance from the start angle [rad]", false,
                 start_tolerance_rad),
      NUMBER_KEY("start.approach_speed",
                 "position mode: speed of the move to the start angle [rad/s]", false,
                 approach_speed_rad_s),
      NUMBER_KEY("stop.ramp", "controlled stop: ramp the setpoint to hold over this time [s]",
                 false, stop_ramp_s),
  };
  return table;
}

#undef NUMBER_KEY

const Entry* Find(std::string_view key) {
  for (const Entry& e : Table())
    if (key == e.key) return &e;
  return nullptr;
}

}  // namespace

std::string_view RigPacingName(RigPacing pacing) {
  return pacing == RigPacing::kClock ? "clock" : "sync";
}

epos2::Epos2Config JointRigConfig::UnsetDrive() {
  epos2::Epos2Config d;
  d.mode = epos2::Epos2Mode::kPosition;
  d.units.encoder_lines_per_revolution = 0;
  d.units.gear_ratio = kNaN;
  d.units.torque_constant_nm_per_a = kNaN;
  d.units.gear_efficiency = kNaN;
  d.continuous_current_limit_a = kNaN;
  d.output_current_limit_a = kNaN;
  d.max_following_error_rad = kNaN;
  d.max_velocity_rad_s = kNaN;
  d.quick_stop_deceleration_rad_s2 = kNaN;
  d.profile_velocity_rad_s = kNaN;
  d.profile_acceleration_rad_s2 = 5.0;
  d.profile_deceleration_rad_s2 = 5.0;
  return d;
}

world::SensorToJointMapping JointRigConfig::UnsetMapping() {
  world::SensorToJointMapping m;
  m.sign = kNaN;
  return m;
}

safety::SetpointKind JointRigConfig::SetpointKind() const {
  switch (drive.mode) {
    case epos2::Epos2Mode::kVelocity:
      return safety::SetpointKind::kVelocity;
    case epos2::Epos2Mode::kCurrent:
      return safety::SetpointKind::kCurrent;
    case epos2::Epos2Mode::kPosition:
    case epos2::Epos2Mode::kProfilePosition:
      break;
  }
  return safety::SetpointKind::kPosition;
}

void JointRigConfig::SetValue(std::string_view key, std::string_view value) {
  const Entry* e = Find(key);
  if (e == nullptr) {
    std::string known;
    for (const Entry& x : Table()) known += (known.empty() ? "" : ", ") + std::string(x.key);
    throw std::invalid_argument("unknown rig key \"" + std::string(key) + "\"; known: " + known);
  }
  JointRigConfig copy = *this;
  e->set(copy, key, value);
  *this = std::move(copy);
}

bool JointRigConfig::IsKey(std::string_view key) { return Find(key) != nullptr; }

std::vector<std::string> JointRigConfig::Sections() {
  return {"can",      "epos2", "netft", "sensor_to_joint", "tare", "limits",
          "realtime", "start", "stop"};
}

std::vector<JointRigConfig::KeyInfo> JointRigConfig::Keys() const {
  std::vector<KeyInfo> out;
  for (const Entry& e : Table()) out.push_back({e.key, e.get(*this), e.help, e.required});
  return out;
}

std::vector<std::string> JointRigConfig::Problems() const {
  std::vector<std::string> out;
  for (const Entry& e : Table())
    if (e.required && e.get(*this).empty())
      out.push_back(std::string(e.key) + " is missing: " + e.help);
  // Values given but wrong (missing ones were named above).
  epos2::Epos2Config d = drive;
  if (std::isnan(d.profile_velocity_rad_s)) d.profile_velocity_rad_s = d.max_velocity_rad_s / 2;
  bool drive_complete = d.units.encoder_lines_per_revolution > 0;
  for (double v :
       {d.units.gear_ratio, d.units.torque_constant_nm_per_a, d.units.gear_efficiency,
        d.continuous_current_limit_a, d.output_current_limit_a, d.max_following_error_rad,
        d.max_velocity_rad_s, d.quick_stop_deceleration_rad_s2})
    drive_complete = drive_complete && !std::isnan(v);
  if (drive_complete)
    for (const std::string& p : epos2::Problems(d)) out.push_back("epos2: " + p);
  if (drive.node_id == master_node_id)
    out.push_back("epos2.node_id = " + std::to_string(drive.node_id) +
                  " is not allowed: it is can.master_node_id, the master's own node id on the "
                  "bus; give the drive its own (its DIP switches), 1..127 other than " +
                  std::to_string(master_node_id));
  if (const std::string why = NotADeviceAddress(netft_address); !why.empty())
    out.push_back("netft.address = " + netft_address + " is not allowed: " + why +
                  " cannot be the Net F/T box; give the box's own unicast IPv4 address");
  if (!can_uri.empty()) {
    const can::CanUri uri = can::ParseCanUri(can_uri);
    if (uri.scheme == can::CanScheme::kCannelloni)
      if (const std::string why = NotADeviceAddress(uri.host); !why.empty())
        out.push_back("can.uri = " + can_uri + " is not allowed: its host " + uri.host + " is " +
                      why +
                      ", not a cannelloni gateway; give the gateway's own unicast IPv4 "
                      "address");
  }
  if (d.master_heartbeat_timeout <= master_heartbeat_period)
    out.push_back("epos2.master_heartbeat_timeout = " + Seconds(d.master_heartbeat_timeout) +
                  " s is not allowed: it must exceed can.master_heartbeat_period = " +
                  Seconds(master_heartbeat_period) + " s");
  if (!std::isnan(mapping.sign))
    for (const std::string& p : world::Problems(mapping, "sensor_to_joint.")) out.push_back(p);
  for (const std::string& p : safety::Problems(limits, "limits."))
    if (p.find("is missing") == std::string::npos) out.push_back(p);
  if (!(counts_per_force > 0))
    out.push_back("netft.counts_per_force = " + Number(counts_per_force) + " must be > 0");
  if (!(counts_per_torque > 0))
    out.push_back("netft.counts_per_torque = " + Number(counts_per_torque) + " must be > 0");
  auto positive = [&](const char* key, double v) {
    if (!(v > 0)) out.push_back(std::string(key) + " = " + Number(v) + " must be > 0");
  };
  positive("netft.start_timeout", netft_start_timeout_s);
  positive("tare.duration", tare_duration_s);
  positive("tare.max_force", tare.max_force_n);
  positive("tare.max_torque", tare.max_torque_nm);
  positive("tare.max_spread", tare.max_spread);
  positive("tare.max_velocity", tare_max_velocity_rad_s);
  positive("start.approach_speed", approach_speed_rad_s);
  positive("stop.ramp", stop_ramp_s);
  if (!(start_tolerance_rad >= 0))
    out.push_back("start.tolerance = " + Number(start_tolerance_rad) + " must be >= 0");
  if (!(sync_timeout_s > 0 && sync_timeout_s < period_s))
    out.push_back("realtime.sync_timeout = " + Number(sync_timeout_s) +
                  " s is not allowed: it must be > 0 and below the controller period (" +
                  Number(period_s) + " s)");
  if (tare_duration_s > 0 && tare_duration_s / period_s < static_cast<double>(tare.min_samples))
    out.push_back("tare.duration = " + Number(tare_duration_s) + " s gives fewer ticks than " +
                  "tare.min_samples = " + std::to_string(tare.min_samples));
  // The braking distance is computed with limits.braking_deceleration: the drive must brake at
  // least that hard, or the supervisor's stopping point is too optimistic.
  if (std::isfinite(limits.braking_deceleration_rad_s2) &&
      std::isfinite(drive.quick_stop_deceleration_rad_s2) &&
      limits.braking_deceleration_rad_s2 > drive.quick_stop_deceleration_rad_s2)
    out.push_back("limits.braking_deceleration = " + Number(limits.braking_deceleration_rad_s2) +
                  " rad/s^2 is above epos2.quick_stop_deceleration = " +
                  Number(drive.quick_stop_deceleration_rad_s2) +
                  " rad/s^2: the drive brakes with the latter, so the braking distance would be "
                  "underestimated; make it <= the drive's");
  if (SetpointKind() == safety::SetpointKind::kPosition && std::isfinite(limits.setpoint_rate) &&
      approach_speed_rad_s > limits.setpoint_rate)
    out.push_back("start.approach_speed = " + Number(approach_speed_rad_s) +
                  " rad/s is above limits.setpoint_rate = " + Number(limits.setpoint_rate) +
                  " rad/s: the approach would trip the supervisor");
  if (std::isfinite(limits.velocity_rad_s) && approach_speed_rad_s > limits.velocity_rad_s)
    out.push_back("start.approach_speed = " + Number(approach_speed_rad_s) +
                  " rad/s is above limits.velocity = " + Number(limits.velocity_rad_s) + " rad/s");
  return out;
}

netft::NetFtClient::Options JointRigConfig::SensorOptions() const {
  netft::NetFtClient::Options o;
  o.host = netft_address;
  o.port = netft_port;
  o.local_port = netft_local_port;
  o.calibration = netft::NetFtCalibration(counts_per_force, counts_per_torque);
  return o;
}

namespace {

// connect() of a UDP socket only looks the route up: no packet leaves. ENETUNREACH / EHOSTUNREACH
// mean this machine cannot reach the address at all.
std::string RouteProblem(const std::string& what, const std::string& host, std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1)
    return what + ": \"" + host + "\" is not a numeric IPv4 address";
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return what + ": cannot make a UDP socket: " + std::strerror(errno);
  std::string problem;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    problem = what + ": " + host + ":" + std::to_string(port) +
              " is unreachable from this "
              "machine (" +
              std::strerror(errno) + "): check the address and the network";
  ::close(fd);
  return problem;
}

std::string SensorProbeProblem(const JointRigConfig& c) {
  try {
    netft::NetFtClient client(c.SensorOptions());
    const auto begin = std::chrono::steady_clock::now();
    const auto timeout = std::chrono::duration<double>(c.netft_start_timeout_s);
    auto next_request = begin;
    while (!client.has_sample() && std::chrono::steady_clock::now() - begin < timeout) {
      if (std::chrono::steady_clock::now() >= next_request) {
        client.StartStreaming();  // one datagram; it may be lost
        next_request += std::chrono::milliseconds(50);
      }
      client.Poll(std::chrono::milliseconds(10));
    }
    const bool answered = client.has_sample();
    const std::uint64_t refused = client.stats().socket_errors;
    client.StopStreaming();
    if (answered) return "";
    char text[96];
    std::snprintf(text, sizeof text, "%.3g s", c.netft_start_timeout_s);
    return "netft.address: no record from the Net F/T at " + client.endpoint() + " within " + text +
           (refused > 0 ? std::string(": nothing listens there (ICMP port unreachable)")
                        : std::string(": no answer (is the box on, at this address, on this "
                                      "network?)"));
  } catch (const std::exception& e) {
    return std::string("netft.address: ") + e.what();
  }
}

}  // namespace

std::vector<std::string> ReachabilityProblems(const JointRigConfig& c, bool probe_sensor) {
  std::vector<std::string> out;
  if (!c.can_uri.empty()) {
    const can::CanUri uri = can::ParseCanUri(c.can_uri);
    if (uri.scheme == can::CanScheme::kSlcan) {
      struct stat st {};
      if (::stat(uri.device.c_str(), &st) != 0)
        out.push_back("can.uri: " + uri.device + ": " + std::strerror(errno) +
                      " (is the USB-CAN adapter plugged in?)");
      else if (!S_ISCHR(st.st_mode))
        out.push_back("can.uri: " + uri.device + " is not a character device (a tty)");
    } else if (uri.scheme == can::CanScheme::kCannelloni) {
      const std::string p = RouteProblem("can.uri", uri.host, uri.port);
      if (!p.empty()) out.push_back(p);
    } else if (uri.scheme == can::CanScheme::kSocketCan) {
      if (if_nametoindex(uri.device.c_str()) == 0)
        out.push_back("can.uri: the kernel has no network interface \"" + uri.device +
                      "\" (ip link show; for a USB adapter in slcan mode use slcan:/dev/ttyACM0)");
    }
  }
  if (!c.netft_address.empty()) {
    const std::string p = RouteProblem("netft.address", c.netft_address, c.netft_port);
    if (!p.empty())
      out.push_back(p);
    else if (probe_sensor) {
      const std::string q = SensorProbeProblem(c);
      if (!q.empty()) out.push_back(q);
    }
  }
  return out;
}

}  // namespace forcesync::hardware::rig
