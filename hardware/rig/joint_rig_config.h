#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "config/key_table.h"
#include "hardware/epos2/epos2_config.h"
#include "hardware/netft/netft_client.h"
#include "hardware/realtime/real_time_privileges.h"
#include "hardware/safety/safety_limits.h"
#include "hardware/world/sensor_to_joint_mapping.h"
#include "hardware/world/wrench_tare.h"

namespace forcesync::hardware::rig {

/// How the rig's ticks are timed.
enum class RigPacing {
  /// Absolute deadlines on the monotonic clock; each tick reads the drive's answer to the
  /// previous SYNC, sends the command, then this tick's SYNC.
  kClock,
  /// The SYNC goes out at each deadline and the tick waits (up to sync_timeout) for the drive's
  /// answer to it, so the controller reads the joint as it was at this SYNC; the command is applied
  /// at the next one. A cycle whose answer does not come in time is a missed deadline.
  kSync,
};
std::string_view RigPacingName(RigPacing pacing);

/// Everything about the robot that a hardware run needs besides the controller: the CAN bus and
/// the CANopen master, the EPOS2 (node, units, the limits written to it, heartbeats), the Net F/T
/// (address, calibration), where the sensor sits relative to the joint, the tare, the safety
/// limits, the real-time settings and how to start and stop. Every value has a dotted key
/// (SetValue, Keys) — the rig YAML's (docs/running_on_the_robot.md lists them). Values the
/// integrator must give (the bus, the units, the drive's limits, the sensor's address and sign,
/// the safety limits) start unset, and Problems() names each one that still is. Units SI; times in
/// seconds in the keys.
struct JointRigConfig {
  // CAN bus and the CANopen master.
  std::string can_uri;  ///< can.uri (hardware/can URIs); required
  std::uint8_t master_node_id = 0x7F;
  std::chrono::milliseconds master_heartbeat_period{10};
  std::chrono::milliseconds sdo_timeout{200};

  /// The EPOS2: node id, units, limits, heartbeats. Its mode comes from the controller's
  /// drive.mode (SetDriveMode); the unit and limit fields the integrator must give start unset.
  epos2::Epos2Config drive = UnsetDrive();

  // Net F/T.
  std::string netft_address;  ///< netft.address, numeric IPv4; required
  std::uint16_t netft_port = 49152;
  std::uint16_t netft_local_port = 0;
  double counts_per_force = netft::NetFtCalibration::kAtiDefaultCounts;
  double counts_per_torque = netft::NetFtCalibration::kAtiDefaultCounts;
  /// How long to wait for the first record after the streaming request [s] > 0.
  double netft_start_timeout_s = 0.5;

  world::SensorToJointMapping mapping = UnsetMapping();
  world::TareLimits tare;
  double tare_duration_s = 0.5;  ///< [s] > 0: how long the joint is held still for the tare
  /// When the tare is taken: with the drive holding the joint (after enable and the approach), or
  /// before enabling, the joint at rest by itself (its gearbox or brake holds it).
  enum class TareWhen { kEnabled, kDisabled };
  TareWhen tare_when = TareWhen::kEnabled;
  double tare_max_velocity_rad_s = 0.01;  ///< |θ̇| allowed during the tare [rad/s] > 0

  safety::SafetyLimits limits;

  realtime::RealTimeRequest realtime;
  bool require_realtime = false;  ///< a refused privilege ends the run before it starts
  RigPacing pacing = RigPacing::kClock;
  double sync_timeout_s = 0.0005;  ///< sync pacing: the longest wait for the drive's answer [s]

  /// The joint may start this far from the controller's start angle [rad] ≥ 0 in velocity and
  /// current mode (position mode moves it there unless it is within a step the setpoint rate
  /// allows).
  double start_tolerance_rad = 0.0175;
  /// Position mode: the approach to the start angle moves at most this fast [rad/s] > 0.
  double approach_speed_rad_s = 0.1;
  /// A controlled stop ramps the setpoint to hold over this time [s] > 0, then disables.
  double stop_ramp_s = 0.3;

  /// The controller's period [s] (the rig ticks at it); set by the caller from the controller.
  double period_s = 1e-3;

  static epos2::Epos2Config UnsetDrive();
  static world::SensorToJointMapping UnsetMapping();

  /// Sets the EPOS2's mode from the controller's (position, velocity or current).
  void SetDriveMode(epos2::Epos2Mode mode) { drive.mode = mode; }
  safety::SetpointKind SetpointKind() const;

  /// The keys of the rig file, declared once in the key system (config::KeyTable: the parser of
  /// numbers, whole numbers, booleans, durations and choices every command shares).
  static const config::KeyTable<JointRigConfig>& Table();
  /// Sets one value by its dotted key ("can.uri", "limits.velocity", …). std::invalid_argument
  /// naming the key and, for an unknown key, listing the known ones; for a bad value, what is
  /// allowed. Unchanged on error.
  config::KeyAssignment SetValue(std::string_view key, std::string_view value);
  /// True if `key` is one of this config's keys (the rest of a rig file is the controller's).
  static bool IsKey(std::string_view key);
  /// The first component of every key ("can", "epos2", "netft", "sensor_to_joint", "tare",
  /// "limits", "realtime", "start", "stop").
  static std::vector<std::string> Sections();
  /// Every key with its value ("" when unset), what it allows and whether it is required.
  std::vector<config::KeyInfo> Keys() const;

  /// Every violated rule and every required value still unset, one sentence each naming the key:
  /// a value outside what its key allows, then the rules between keys.
  /// Among the rules, what cannot be a device on the bus or the network, decided from the values
  /// alone (no socket is made): the drive's node id equal to the master's, a netft.address (or a
  /// cannelloni host) that is unspecified (0.0.0.0/8), broadcast (255.255.255.255), multicast
  /// (224.0.0.0/4) or reserved (240.0.0.0/4).
  std::vector<std::string> Problems() const;
  /// The problems of what every robot's rig shares — the bus, the sensor, the tare, real time,
  /// start and stop (the sections can, netft, tare, realtime, start, stop) — leaving the drive,
  /// the limits and the sensor's mapping to the robot's own config (an arm's two joints).
  std::vector<std::string> CommonProblems() const;
  /// Whether `key` is in one of the common sections (can, netft, tare, realtime, start, stop).
  static bool IsCommonKey(std::string_view key);
  /// The rules of one joint's drive and limits against these settings (the master's node id and
  /// heartbeat, the approach speed), each sentence naming its key with `prefix` ("joint1.":
  /// "joint1.epos2.node_id"); the limits' missing values are left to the key table.
  std::vector<std::string> JointRules(const epos2::Epos2Config& joint_drive,
                                      const safety::SafetyLimits& joint_limits,
                                      const std::string& prefix) const;
  /// The key table's part of Problems(): required keys unset, values outside their key's range
  /// (`common_only`: of the common sections alone).
  std::vector<std::string> KeyProblems(bool common_only) const;
  /// CommonProblems()'s rules between keys (addresses, the sync timeout, the tare's length).
  std::vector<std::string> CommonRules() const;
  /// The NetFtClient's options (host, ports, calibration). Throws std::invalid_argument for a bad
  /// calibration.
  netft::NetFtClient::Options SensorOptions() const;
};

/// Problems with the addresses of `config`, found without sending anything on the CAN bus: a
/// missing slcan device (or one that is not a character device), a SocketCAN interface the kernel
/// does not have, an IPv4 host (Net F/T, cannelloni) with no route from this machine (a UDP
/// socket's connect() looks the route up without a packet) and — with `probe_sensor` — a Net F/T
/// that does not answer a streaming request with a record within netft.start_timeout (nothing
/// listens there, or nothing is there). Empty if none.
std::vector<std::string> ReachabilityProblems(const JointRigConfig& config,
                                              bool probe_sensor = true);

}  // namespace forcesync::hardware::rig
