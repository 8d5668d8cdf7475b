#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "config/config_request.h"
#include "config/key_table.h"
#include "config/usage_error.h"
#include "diagrams/wrist_config.h"
#include "emulation/devices/netft_box_emulator.h"
#include "emulation/netft_axis_mapping.h"
#include "hardware/epos2/epos2_units.h"

namespace forcesync::emulation {

/// When the simulated world's clock starts (SimulatedWristPhysics::Start).
enum class WorldStart {
  kBoot,    ///< when the emulator is ready: the hand moves the joint, powered or not
  kEnable,  ///< when the drive first reaches Operation enabled (+ world.start_delay)
};

/// The settings of every rig's emulator, whatever its world (keys declared once,
/// AddSharedEmulatorKeys): the Net F/T box's netft.rate [Hz] (0, 10000], netft.counts_per_force,
/// netft.counts_per_torque (> 0), netft.range_force [N] and netft.range_torque [N m] (> 0: the
/// saturation limits of every axis), netft.seed (of the drop/reorder faults); the world's
/// world.start (boot | enable), world.start_delay [s] ≥ 0, world.log_period [s] ≥ 0 (0: no world
/// lines).
struct EmulatorSharedConfig {
  double netft_rate_hz = 1000.0;
  double counts_per_force = 1e6;
  double counts_per_torque = 1e6;
  double range_force_n = 500.0;
  double range_torque_nm = 20.0;
  std::uint32_t netft_seed = 1;

  WorldStart world_start = WorldStart::kEnable;
  double world_start_delay_s = 0.0;
  double world_log_period_s = 0.01;

  hardware::netft::NetFtCalibration Calibration() const;
};

/// Appends the keys of EmulatorSharedConfig to a rig emulator's table (C derives from it).
template <class C>
void AddSharedEmulatorKeys(config::KeyTable<C>& t) {
  using config::Closed;
  using config::NumberKey;
  using config::Positive;
  t.Add(NumberKey<C>("netft.rate", "Net F/T RDT output rate [Hz]", [](C& c) -> double& {
          return c.netft_rate_hz;
        }).Allowed(config::OpenClosed(0, 10000, "Hz")));
  t.Add(NumberKey<C>("netft.counts_per_force", "Net F/T counts per N (ATI's default 1e6)",
                     [](C& c) -> double& { return c.counts_per_force; })
            .Allowed(Positive()));
  t.Add(NumberKey<C>("netft.counts_per_torque", "Net F/T counts per N m (ATI's default 1e6)",
                     [](C& c) -> double& { return c.counts_per_torque; })
            .Allowed(Positive()));
  t.Add(NumberKey<C>("netft.range_force", "saturation limit of each force axis [N]",
                     [](C& c) -> double& { return c.range_force_n; })
            .Allowed(Positive("N")));
  t.Add(NumberKey<C>("netft.range_torque", "saturation limit of each torque axis [N m]",
                     [](C& c) -> double& { return c.range_torque_nm; })
            .Allowed(Positive("N m")));
  t.Add(config::WholeKey<C>(
      "netft.seed", "seed of the rdt-drop and rdt-reorder faults",
      [](C& c) -> std::uint32_t& { return c.netft_seed; }, 0, 0xFFFFFFFFLL));
  t.Add(config::ChoiceKey<C>("world.start",
                             "when the world's clock starts: enable (the drive first enabled) | "
                             "boot (the emulator ready)",
                             [](C& c) -> WorldStart& { return c.world_start; },
                             {{"enable", WorldStart::kEnable}, {"boot", WorldStart::kBoot}}));
  t.Add(NumberKey<C>("world.start_delay", "world clock starts this long after world.start [s]",
                     [](C& c) -> double& { return c.world_start_delay_s; })
            .Allowed(Closed(0, 1e6, "s")));
  t.Add(NumberKey<C>("world.log_period", "period of the world's log lines [s] (0: none)",
                     [](C& c) -> double& { return c.world_log_period_s; })
            .Allowed(Closed(0, 1e6, "s")));
}

/// Everything `forcesync emulate --rig wrist` plays, as config keys:
/// - `wrist`: every key of `forcesync simulate --rig wrist` (WristConfig: human.*, intention.*,
///   joint.*, motor.*, drive.*, sensor.*, integrator.*, the scenario …), so that one YAML file
///   serves both; the world's keys act here, the controller's (impedance.*, adaptive.*, …, the
///   run's duration) are accepted, validated and not used, and drive.mode is not used either (the
///   master chooses the mode by 0x6060);
/// - the emulated devices' own keys (Keys() lists them with their defaults):
///   epos2.node_id (1..127), epos2.encoder_lines (16..2500000 lines per motor revolution, 4
///   counts each), epos2.invert_direction; netft.axis, netft.sign, netft.lever_arm [m] (the
///   NetFtAxisMapping); and those of every rig's emulator (EmulatorSharedConfig).
/// The drive's units are the physics': gear ratio motor.N, torque constant motor.k_t, efficiency
/// motor.efficiency, with epos2.encoder_lines and epos2.invert_direction.
struct RigEmulatorConfig : EmulatorSharedConfig {
  diagrams::WristConfig wrist;

  std::uint8_t node_id = 1;
  std::int64_t encoder_lines = 500;
  bool invert_direction = false;

  NetFtAxisMapping::Axis axis = NetFtAxisMapping::Axis::kTz;
  double axis_sign = 1.0;
  double lever_arm_m = 0.05;

  /// The emulator's own keys (the key system's table: config/key_table.h).
  static const config::KeyTable<RigEmulatorConfig>& EmulatorKeyTable();
  /// Sets one key: an emulator key here, any other key through the wrist's table.
  /// std::invalid_argument naming the key and what is allowed (an unknown key lists the
  /// emulator's keys and says where the wrist's are listed). Unchanged on error.
  config::KeyAssignment SetValue(std::string_view key, std::string_view value);
  /// The emulator's own keys, with their current values and meanings.
  std::vector<config::KeyInfo> EmulatorKeys() const;
  /// Every key: the emulator's, then the wrist's.
  std::vector<config::KeyInfo> Keys() const;
  /// The wrist's Validate() and every emulator key's range and the rules between them (the units
  /// must make a valid Epos2UnitConfig); std::invalid_argument naming the key, the value and the
  /// range.
  void Validate() const;

  hardware::epos2::Epos2UnitConfig UnitConfig() const;
  NetFtAxisMapping Mapping() const;
};

/// The config of a run and, for each key set explicitly, where ("FILE:LINE", "--set k=v",
/// "--node-id 3").
struct ResolvedRigEmulatorConfig {
  RigEmulatorConfig config;
  std::map<std::string, std::string> origin;
};

/// Applies `request` to a rig emulator's config C (SetValue, Validate) from its defaults:
/// defaults < YAML file < explicit flags < --set, in order (config::ApplyConfigRequest), and
/// validates. Where each key was set goes to `origin`. Throws config::UsageError with one line
/// naming the key, where it was set and what is allowed.
template <class C>
C ResolveEmulatorConfig(const config::ConfigRequest& request,
                        std::map<std::string, std::string>* origin) {
  C out;
  config::KeyOrigins origins = config::ApplyConfigRequest(
      request,
      [&](std::string_view key, std::string_view value) { return out.SetValue(key, value); });
  *origin = std::move(origins.where);
  try {
    out.Validate();
  } catch (const std::exception& e) {
    throw config::UsageError(config::WithOrigins(e.what(), *origin));
  }
  return out;
}

/// ResolveEmulatorConfig for the wrist.
ResolvedRigEmulatorConfig ResolveRigEmulatorConfig(const config::ConfigRequest& request);

}  // namespace forcesync::emulation
