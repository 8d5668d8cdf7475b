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
#include "hardware/rig/rig_mechanics.h"

namespace forcesync::hardware::rig {

namespace {

using C = JointRigConfig;
using config::FormatNumber;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Seconds(std::chrono::milliseconds ms) {
  return FormatNumber(static_cast<double>(ms.count()) / 1000.0);
}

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

// A number of the rig file. Those the integrator must give start unset (NaN, shown as ""); the
// rules between them are Problems()'; the table refuses only what is not finite, or outside
// `allowed` where one key alone decides.
template <class Ref>
config::KeyEntry<C> RigNumber(std::string key, std::string help, Ref ref,
                              config::Interval allowed = config::AnyFinite()) {
  return config::NumberKey<C>(std::move(key), std::move(help), ref).Allowed(std::move(allowed));
}

config::KeyEntry<C> Axis(std::string key, std::string help, world::SensorAxis& (*ref)(C&)) {
  return config::ChoiceKey<C>(
      std::move(key), std::move(help), ref,
      {{"x", world::SensorAxis::kX}, {"y", world::SensorAxis::kY}, {"z", world::SensorAxis::kZ}});
}

config::KeyTable<C> BuildTable() {
  using config::FlagKey;
  using config::MillisecondsKey;
  using config::NonNegative;
  using config::Positive;
  using config::WholeKey;
  config::KeyTable<C> t;
  t.Add(config::TextKey<C>(
            "can.uri",
            "the CAN bus: socketcan:IFACE | slcan:DEVICE[?bitrate=N] | "
            "cannelloni:HOST:PORT[?local=L]",
            [](C& c) -> std::string& { return c.can_uri; },
            [](std::string_view k, std::string_view v) {
              try {
                can::ParseCanUri(v);
              } catch (const std::invalid_argument& e) {
                throw std::invalid_argument(std::string(k) + ": " + e.what());
              }
            })
            .Allowed("a CAN URI")
            .Required());
  t.Add(WholeKey<C>(
      "can.master_node_id", "the master's own node id (its heartbeat is 0x700 + it)",
      [](C& c) -> std::uint8_t& { return c.master_node_id; }, 1, 127));
  t.Add(MillisecondsKey<C>(
      "can.master_heartbeat_period", "the master's heartbeat period [s]",
      [](C& c) -> std::chrono::milliseconds& { return c.master_heartbeat_period; }, 1, 65535));
  t.Add(MillisecondsKey<C>(
      "can.sdo_timeout", "timeout of each SDO confirmation at start-up [s]",
      [](C& c) -> std::chrono::milliseconds& { return c.sdo_timeout; }, 1, 60000));

  t.Add(WholeKey<C>(
      "epos2.node_id", "the EPOS2's node id (its DIP switches)",
      [](C& c) -> std::uint8_t& { return c.drive.node_id; }, 1, 127));
  {
    auto lines = WholeKey<C>(
        "epos2.encoder_lines", "encoder lines per MOTOR revolution (0x2210:01; 4 qc per line)",
        [](C& c) -> std::int64_t& { return c.drive.units.encoder_lines_per_revolution; }, 16,
        2500000);
    lines.get = [](const C& c) {
      return c.drive.units.encoder_lines_per_revolution > 0
                 ? std::to_string(c.drive.units.encoder_lines_per_revolution)
                 : std::string();
    };
    t.Add(std::move(lines).Required());
  }
  t.Add(RigNumber("epos2.gear_ratio", "motor revolutions per joint revolution (the transmission)",
                  [](C& c) -> double& { return c.drive.units.gear_ratio; })
            .Required());
  t.Add(RigNumber(
            "epos2.torque_constant", "motor torque constant k_t [N m/A]",
            [](C& c) -> double& { return c.drive.units.torque_constant_nm_per_a; },
            config::AnyFinite("N m/A"))
            .Required());
  t.Add(RigNumber("epos2.gear_efficiency", "transmission efficiency (0, 1]", [](C& c) -> double& {
          return c.drive.units.gear_efficiency;
        }).Required());
  t.Add(FlagKey<C>("epos2.invert_direction",
                   "true if a positive joint angle is a negative motor angle",
                   [](C& c) -> bool& { return c.drive.units.invert_direction; }));
  t.Add(RigNumber(
            "epos2.continuous_current_limit", "the drive's continuous current limit 0x6410:01 [A]",
            [](C& c) -> double& { return c.drive.continuous_current_limit_a; },
            config::AnyFinite("A"))
            .Required());
  t.Add(RigNumber(
            "epos2.output_current_limit",
            "the drive's peak current limit 0x6410:02 [A] (<= 2 x continuous)",
            [](C& c) -> double& { return c.drive.output_current_limit_a; }, config::AnyFinite("A"))
            .Required());
  t.Add(RigNumber(
            "epos2.max_following_error", "position modes: the drive faults beyond it 0x6065 [rad]",
            [](C& c) -> double& { return c.drive.max_following_error_rad; },
            config::AnyFinite("rad"))
            .Required());
  t.Add(RigNumber(
            "epos2.max_velocity", "the drive's velocity limit 0x607F [rad/s, joint]",
            [](C& c) -> double& { return c.drive.max_velocity_rad_s; }, config::AnyFinite("rad/s"))
            .Required());
  t.Add(RigNumber(
            "epos2.quick_stop_deceleration", "quick stop ramp 0x6085 [rad/s^2, joint]",
            [](C& c) -> double& { return c.drive.quick_stop_deceleration_rad_s2; },
            config::AnyFinite("rad/s^2"))
            .Required());
  t.Add(RigNumber(
      "epos2.profile_velocity", "profile moves 0x6081 [rad/s]; unset = max_velocity / 2",
      [](C& c) -> double& { return c.drive.profile_velocity_rad_s; }, config::AnyFinite("rad/s")));
  t.Add(RigNumber(
      "epos2.profile_acceleration", "profile moves 0x6083 [rad/s^2]",
      [](C& c) -> double& { return c.drive.profile_acceleration_rad_s2; },
      config::AnyFinite("rad/s^2")));
  t.Add(RigNumber(
      "epos2.profile_deceleration", "profile moves 0x6084 [rad/s^2]",
      [](C& c) -> double& { return c.drive.profile_deceleration_rad_s2; },
      config::AnyFinite("rad/s^2")));
  t.Add(MillisecondsKey<C>(
      "epos2.heartbeat_period", "the drive's heartbeat 0x1017 [s]",
      [](C& c) -> std::chrono::milliseconds& { return c.drive.drive_heartbeat_period; }, 1, 65535));
  t.Add(MillisecondsKey<C>(
      "epos2.heartbeat_timeout", "the master reports the drive lost after this [s]",
      [](C& c) -> std::chrono::milliseconds& { return c.drive.drive_heartbeat_timeout; }, 1,
      65535));
  t.Add(MillisecondsKey<C>(
      "epos2.master_heartbeat_timeout",
      "the drive faults when the master's heartbeat stops this long 0x1016 "
      "[s]",
      [](C& c) -> std::chrono::milliseconds& { return c.drive.master_heartbeat_timeout; }, 1,
      65535));
  t.Add(WholeKey<C>(
      "epos2.status_every_n_syncs", "TPDO2 (statusword, current) every n-th SYNC",
      [](C& c) -> std::uint8_t& { return c.drive.status_every_n_syncs; }, 1, 240));
  t.Add(MillisecondsKey<C>(
      "epos2.state_transition_timeout", "longest 402 state change [s]",
      [](C& c) -> std::chrono::milliseconds& { return c.drive.state_transition_timeout; }, 1,
      60000));
  t.Add(MillisecondsKey<C>(
      "epos2.boot_timeout", "longest wait for the boot-up after NMT reset [s]",
      [](C& c) -> std::chrono::milliseconds& { return c.drive.boot_timeout; }, 1, 60000));

  t.Add(config::TextKey<C>(
            "netft.address", "the Net F/T box's numeric IPv4 address",
            [](C& c) -> std::string& { return c.netft_address; },
            [](std::string_view k, std::string_view v) {
              in_addr a{};
              const std::string text(v);
              if (inet_pton(AF_INET, text.c_str(), &a) != 1)
                throw std::invalid_argument(std::string(k) + ": \"" + text +
                                            "\" is not a numeric IPv4 address (a.b.c.d)");
            })
            .Allowed("a numeric IPv4 address")
            .Required());
  t.Add(WholeKey<C>(
      "netft.port", "the box's RDT port (49152)",
      [](C& c) -> std::uint16_t& { return c.netft_port; }, 1, 65535));
  t.Add(WholeKey<C>(
      "netft.local_port", "our UDP port (0: any free one)",
      [](C& c) -> std::uint16_t& { return c.netft_local_port; }, 0, 65535));
  t.Add(RigNumber(
      "netft.counts_per_force", "calibration: counts per N (the box's cfgcpf)",
      [](C& c) -> double& { return c.counts_per_force; }, Positive()));
  t.Add(RigNumber(
      "netft.counts_per_torque", "calibration: counts per N m (the box's cfgcpt)",
      [](C& c) -> double& { return c.counts_per_torque; }, Positive()));
  t.Add(RigNumber(
      "netft.start_timeout", "longest wait for the first record [s]",
      [](C& c) -> double& { return c.netft_start_timeout_s; }, Positive("s")));

  t.Add(Axis("sensor_to_joint.axis", "the sensor axis parallel to the joint axis",
             [](C& c) -> world::SensorAxis& { return c.mapping.axis; }));
  t.Add(RigNumber("sensor_to_joint.sign",
                  "+1 | -1: the sign that makes tau the torque the joint applies to the hand",
                  [](C& c) -> double& { return c.mapping.sign; })
            .Required());
  t.Add(RigNumber(
      "sensor_to_joint.lever_arm", "distance joint axis -> sensor origin [m]",
      [](C& c) -> double& { return c.mapping.lever_arm_m; }, config::AnyFinite("m")));
  t.Add(Axis("sensor_to_joint.lever_direction",
             "the sensor axis from the joint axis to the sensor origin (perpendicular to axis)",
             [](C& c) -> world::SensorAxis& { return c.mapping.lever_direction; }));

  t.Add(RigNumber(
      "tare.duration", "the joint is held still this long for the tare [s]",
      [](C& c) -> double& { return c.tare_duration_s; }, Positive("s")));
  t.Add(config::ChoiceKey<C>(
      "tare.when",
      "enabled (the drive holds the joint) | disabled (before enabling, joint at rest)",
      [](C& c) -> C::TareWhen& { return c.tare_when; },
      {{"enabled", C::TareWhen::kEnabled}, {"disabled", C::TareWhen::kDisabled}}));
  t.Add(RigNumber(
      "tare.max_force", "largest force offset accepted at the tare [N]",
      [](C& c) -> double& { return c.tare.max_force_n; }, Positive("N")));
  t.Add(RigNumber(
      "tare.max_torque", "largest torque offset accepted at the tare [N m]",
      [](C& c) -> double& { return c.tare.max_torque_nm; }, Positive("N m")));
  t.Add(RigNumber(
      "tare.max_spread", "largest spread of any axis during the tare [N or N m]",
      [](C& c) -> double& { return c.tare.max_spread; }, Positive()));
  t.Add(WholeKey<C>(
      "tare.min_samples", "records the tare needs",
      [](C& c) -> long& { return c.tare.min_samples; }, 1, 10000000));
  t.Add(RigNumber(
      "tare.max_velocity", "largest |joint velocity| during the tare [rad/s]",
      [](C& c) -> double& { return c.tare_max_velocity_rad_s; }, Positive("rad/s")));

  t.Add(RigNumber(
            "limits.angle_min", "lowest joint angle [rad]",
            [](C& c) -> double& { return c.limits.angle_min_rad; }, config::AnyFinite("rad"))
            .Required());
  t.Add(RigNumber(
            "limits.angle_max", "highest joint angle [rad]",
            [](C& c) -> double& { return c.limits.angle_max_rad; }, config::AnyFinite("rad"))
            .Required());
  t.Add(RigNumber(
            "limits.velocity", "|joint velocity| limit [rad/s]",
            [](C& c) -> double& { return c.limits.velocity_rad_s; }, config::AnyFinite("rad/s"))
            .Required());
  t.Add(RigNumber(
            "limits.braking_deceleration",
            "deceleration of a quick stop, for the braking distance [rad/s^2]",
            [](C& c) -> double& { return c.limits.braking_deceleration_rad_s2; },
            config::AnyFinite("rad/s^2"))
            .Required());
  t.Add(RigNumber(
            "limits.current", "|motor current| limit [A]",
            [](C& c) -> double& { return c.limits.current_a; }, config::AnyFinite("A"))
            .Required());
  t.Add(RigNumber(
      "limits.contact_force",
      "|F| limit at the sensor [N] (ISO/TS 15066 hands and fingers, quasi-static)",
      [](C& c) -> double& { return c.limits.contact_force_n; }, config::AnyFinite("N")));
  t.Add(RigNumber(
            "limits.contact_lever_arm",
            "smallest distance from the joint axis at which the hand touches the link [m]",
            [](C& c) -> double& { return c.limits.contact_lever_arm_m; }, config::AnyFinite("m"))
            .Required());
  t.Add(RigNumber(
      "limits.external_torque", "|tau| limit [N m]; unset = contact_force x contact_lever_arm",
      [](C& c) -> double& { return c.limits.external_torque_nm; }, config::AnyFinite("N m")));
  t.Add(RigNumber("limits.setpoint_rate",
                  "|d setpoint/dt| limit [rad/s | rad/s^2 | A/s by drive.mode]",
                  [](C& c) -> double& { return c.limits.setpoint_rate; })
            .Required());
  t.Add(RigNumber(
            "limits.sensor_age", "oldest force/torque record the controller may use [s]",
            [](C& c) -> double& { return c.limits.sensor_age_s; }, config::AnyFinite("s"))
            .Required());
  t.Add(RigNumber(
      "limits.drive_feedback_age", "oldest drive position/velocity feedback [s]",
      [](C& c) -> double& { return c.limits.drive_feedback_age_s; }, config::AnyFinite("s")));
  t.Add(WholeKey<C>(
      "limits.deadline_misses", "consecutive missed deadlines that end the run",
      [](C& c) -> int& { return c.limits.deadline_misses; }, 1, 1000000));

  t.Add(config::ChoiceKey<C>("realtime.pacing",
                             "clock (absolute deadlines) | sync (wait for the drive's SYNC answer)",
                             [](C& c) -> RigPacing& { return c.pacing; },
                             {{"clock", RigPacing::kClock}, {"sync", RigPacing::kSync}}));
  t.Add(WholeKey<C>(
      "realtime.priority", "SCHED_FIFO priority 1..99 (0: do not ask)",
      [](C& c) -> int& { return c.realtime.fifo_priority; }, 0, 99));
  t.Add(WholeKey<C>(
      "realtime.cpu", "pin the loop to this CPU (-1: do not pin)",
      [](C& c) -> int& { return c.realtime.cpu; }, -1, 1023));
  t.Add(FlagKey<C>("realtime.lock_memory", "mlockall",
                   [](C& c) -> bool& { return c.realtime.lock_memory; }));
  t.Add(FlagKey<C>("realtime.require", "a refused privilege stops the run before it starts",
                   [](C& c) -> bool& { return c.require_realtime; }));
  t.Add(RigNumber(
      "realtime.sync_timeout", "sync pacing: longest wait for the drive's answer [s]",
      [](C& c) -> double& { return c.sync_timeout_s; }, Positive("s")));

  t.Add(RigNumber(
      "start.tolerance", "velocity/current mode: allowed distance from the start angle [rad]",
      [](C& c) -> double& { return c.start_tolerance_rad; }, NonNegative("rad")));
  t.Add(RigNumber(
      "start.approach_speed", "position mode: speed of the move to the start angle [rad/s]",
      [](C& c) -> double& { return c.approach_speed_rad_s; }, Positive("rad/s")));
  t.Add(RigNumber(
      "stop.ramp", "controlled stop: ramp the setpoint to hold over this time [s]",
      [](C& c) -> double& { return c.stop_ramp_s; }, Positive("s")));
  return t;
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

safety::SetpointKind JointRigConfig::SetpointKind() const { return SetpointKindOf(drive.mode); }

const config::KeyTable<JointRigConfig>& JointRigConfig::Table() {
  static const config::KeyTable<JointRigConfig> table = BuildTable();
  return table;
}

config::KeyAssignment JointRigConfig::SetValue(std::string_view key, std::string_view value) {
  return Table().Set(*this, key, value);
}

bool JointRigConfig::IsKey(std::string_view key) { return Table().Has(key); }

std::vector<std::string> JointRigConfig::Sections() {
  return {"can",      "epos2", "netft", "sensor_to_joint", "tare", "limits",
          "realtime", "start", "stop"};
}

std::vector<config::KeyInfo> JointRigConfig::Keys() const { return Table().Infos(*this); }

bool JointRigConfig::IsCommonKey(std::string_view key) {
  for (const char* section : {"can.", "netft.", "tare.", "realtime.", "start.", "stop."})
    if (key.rfind(section, 0) == 0) return true;
  return false;
}

std::vector<std::string> JointRigConfig::KeyProblems(bool common_only) const {
  return config::KeyTableProblems(
      Table(), *this, [&](const std::string& key) { return !common_only || IsCommonKey(key); });
}

std::vector<std::string> JointRigConfig::CommonRules() const {
  std::vector<std::string> out;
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
  if (sync_timeout_s > 0 && !(sync_timeout_s < period_s))
    out.push_back("realtime.sync_timeout = " + FormatNumber(sync_timeout_s) +
                  " s is not allowed: it must be below the controller period (" +
                  FormatNumber(period_s) + " s)");
  if (tare_duration_s > 0 && tare_duration_s / period_s < static_cast<double>(tare.min_samples))
    out.push_back("tare.duration = " + FormatNumber(tare_duration_s) +
                  " s gives fewer ticks than " +
                  "tare.min_samples = " + std::to_string(tare.min_samples));
  return out;
}

std::vector<std::string> JointRigConfig::CommonProblems() const {
  std::vector<std::string> out = KeyProblems(true);
  for (std::string& p : CommonRules()) out.push_back(std::move(p));
  return out;
}

std::vector<std::string> JointRigConfig::JointRules(const epos2::Epos2Config& joint_drive,
                                                    const safety::SafetyLimits& joint_limits,
                                                    const std::string& prefix) const {
  std::vector<std::string> out;
  const std::string E = prefix + "epos2", L = prefix + "limits.";
  epos2::Epos2Config d = joint_drive;
  if (std::isnan(d.profile_velocity_rad_s)) d.profile_velocity_rad_s = d.max_velocity_rad_s / 2;
  bool drive_complete = d.units.encoder_lines_per_revolution > 0;
  for (double v :
       {d.units.gear_ratio, d.units.torque_constant_nm_per_a, d.units.gear_efficiency,
        d.continuous_current_limit_a, d.output_current_limit_a, d.max_following_error_rad,
        d.max_velocity_rad_s, d.quick_stop_deceleration_rad_s2})
    drive_complete = drive_complete && !std::isnan(v);
  if (drive_complete)
    for (const std::string& p : epos2::Problems(d)) out.push_back(E + ": " + p);
  if (joint_drive.node_id == master_node_id)
    out.push_back(E + ".node_id = " + std::to_string(joint_drive.node_id) +
                  " is not allowed: it is can.master_node_id, the master's own node id on the "
                  "bus; give the drive its own (its DIP switches), 1..127 other than " +
                  std::to_string(master_node_id));
  if (d.master_heartbeat_timeout <= master_heartbeat_period)
    out.push_back(E + ".master_heartbeat_timeout = " + Seconds(d.master_heartbeat_timeout) +
                  " s is not allowed: it must exceed can.master_heartbeat_period = " +
                  Seconds(master_heartbeat_period) + " s");
  for (const std::string& p : safety::Problems(joint_limits, L))
    if (p.find("is missing") == std::string::npos) out.push_back(p);
  // The braking distance is computed with limits.braking_deceleration: the drive must brake at
  // least that hard, or the supervisor's stopping point is too optimistic.
  if (std::isfinite(joint_limits.braking_deceleration_rad_s2) &&
      std::isfinite(joint_drive.quick_stop_deceleration_rad_s2) &&
      joint_limits.braking_deceleration_rad_s2 > joint_drive.quick_stop_deceleration_rad_s2)
    out.push_back(
        L + "braking_deceleration = " + FormatNumber(joint_limits.braking_deceleration_rad_s2) +
        " rad/s^2 is above " + E +
        ".quick_stop_deceleration = " + FormatNumber(joint_drive.quick_stop_deceleration_rad_s2) +
        " rad/s^2: the drive brakes with the latter, so the braking distance would be "
        "underestimated; make it <= the drive's");
  if (SetpointKindOf(joint_drive.mode) == safety::SetpointKind::kPosition &&
      std::isfinite(joint_limits.setpoint_rate) &&
      approach_speed_rad_s > joint_limits.setpoint_rate)
    out.push_back("start.approach_speed = " + FormatNumber(approach_speed_rad_s) +
                  " rad/s is above " + L +
                  "setpoint_rate = " + FormatNumber(joint_limits.setpoint_rate) +
                  " rad/s: the approach would trip the supervisor");
  if (std::isfinite(joint_limits.velocity_rad_s) &&
      approach_speed_rad_s > joint_limits.velocity_rad_s)
    out.push_back("start.approach_speed = " + FormatNumber(approach_speed_rad_s) +
                  " rad/s is above " + L +
                  "velocity = " + FormatNumber(joint_limits.velocity_rad_s) + " rad/s");
  return out;
}

std::vector<std::string> JointRigConfig::Problems() const {
  // Values given but wrong follow the missing ones.
  std::vector<std::string> out = KeyProblems(false);
  std::vector<std::string> common = CommonRules();
  std::vector<std::string> joint = JointRules(drive, limits, "");
  // The order of the sentences the wrist's users know: the drive's, the addresses, then the rest.
  auto move_if = [&](std::vector<std::string>& from, auto&& test) {
    for (std::string& p : from)
      if (!p.empty() && test(p)) {
        out.push_back(std::move(p));
        p.clear();
      }
  };
  move_if(joint, [](const std::string& p) {
    return p.rfind("epos2: ", 0) == 0 || p.rfind("epos2.node_id", 0) == 0;
  });
  move_if(common, [](const std::string& p) {
    return p.rfind("netft.address", 0) == 0 || p.rfind("can.uri", 0) == 0;
  });
  move_if(joint, [](const std::string& p) { return p.rfind("epos2.master_heartbeat", 0) == 0; });
  if (!std::isnan(mapping.sign))
    for (const std::string& p : world::Problems(mapping, "sensor_to_joint.")) out.push_back(p);
  // The limits' own sentences; the cross rule with the drive's quick stop follows the rest.
  move_if(joint, [](const std::string& p) {
    return p.rfind("limits.", 0) == 0 && p.find(" rad/s^2 is above ") == std::string::npos;
  });
  move_if(common, [](const std::string&) { return true; });
  move_if(joint, [](const std::string&) { return true; });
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
