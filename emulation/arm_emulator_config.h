#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "config/config_request.h"
#include "config/key_table.h"
#include "diagrams/arm_config.h"
#include "emulation/rig_emulator_config.h"
#include "hardware/epos2/epos2_units.h"

namespace forcesync::emulation {

/// Where the emulated Net F/T sensor sits on the arm's hand: the frame its F_x, F_y are in.
enum class ArmSensorFrame {
  kLink2,  ///< the last link's frame: x along link 2 (elbow → hand), y 90° anticlockwise from it
  kTask,   ///< the task (base) frame: x, y of the arm's tip position
};

/// Everything `forcesync emulate --rig arm` plays, as config keys:
/// - `arm`: every key of `forcesync simulate --rig arm` (ArmConfig: the links, the start pose,
///   human.*, intention.*, the scenario, sensor.*, …), so that one YAML file serves both; the
///   world's keys act here (the arm is the closed-form model whatever arm.backend says), the
///   controller's are accepted, validated and not used;
/// - one EPOS2 node per joint, J = 1, 2: jointJ.node_id (1..127, defaults 1 and 2, distinct),
///   jointJ.encoder_lines (16..2500000 lines per motor revolution), jointJ.invert_direction,
///   jointJ.gear_ratio N (> 0), jointJ.torque_constant k_t [N m/A] (> 0), jointJ.efficiency η
///   (0, 1], jointJ.current_limit [A] (> 0, the drive's demand clamp); the defaults are the
///   wrist's motor and gear (maxon, N = 50, k_t = 0.0259 N m/A, η = 0.8: 1.036 N m/A at the
///   joint) and its 6 A limit, the arm's config having no motors of its own;
/// - netft.frame (link2 | task: ArmSensorFrame) and the keys every rig emulator shares
///   (EmulatorSharedConfig: netft.rate, …, world.*).
struct ArmEmulatorConfig : EmulatorSharedConfig {
  /// One joint's drive.
  struct Joint {
    std::uint8_t node_id = 1;
    std::int64_t encoder_lines = 500;
    bool invert_direction = false;
    double gear_ratio = 50.0;
    double torque_constant = 0.0259;  ///< [N m/A]
    double efficiency = 0.8;
    double current_limit = 6.0;  ///< [A]
    /// η N k_t [N m/A]: joint torque per ampere of motor current.
    double TorquePerAmpere() const { return efficiency * gear_ratio * torque_constant; }
  };

  ArmEmulatorConfig();

  diagrams::ArmConfig arm;
  std::array<Joint, 2> joints;
  ArmSensorFrame frame = ArmSensorFrame::kLink2;

  static const config::KeyTable<ArmEmulatorConfig>& EmulatorKeyTable();
  /// Sets one key: an emulator key here, any other through the arm's table. std::invalid_argument
  /// naming the key and what is allowed. Unchanged on error.
  config::KeyAssignment SetValue(std::string_view key, std::string_view value);
  std::vector<config::KeyInfo> EmulatorKeys() const;
  /// The arm's Validate() and every emulator key's range; the node ids distinct; each joint's
  /// units a valid Epos2UnitConfig. std::invalid_argument naming the key, value and range.
  void Validate() const;
  /// Joint j's (0, 1) units for its emulated drive.
  hardware::epos2::Epos2UnitConfig UnitConfig(int j) const;
};

/// ResolveEmulatorConfig for the arm.
ArmEmulatorConfig ResolveArmEmulatorConfig(const config::ConfigRequest& request);

}  // namespace forcesync::emulation
