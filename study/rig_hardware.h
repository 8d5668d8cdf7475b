#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/key_table.h"
#include "diagrams/closed_loop.h"
#include "diagrams/rig_config.h"
#include "hardware/can/can_transport.h"
#include "hardware/realtime/stop_request.h"
#include "hardware/rig/joint_rig.h"
#include "hardware/rig/joint_rig_report.h"
#include "study/usage_error.h"
#include "systems/simulation/logger.h"

namespace forcesync::study {

/// The robot of one `forcesync hardware` run, as the rig file describes it: the keys of the
/// robot's side (the CAN bus, the drives, the sensor and its mounting, the safety limits, the
/// real-time settings), the checks before anything is opened, the robot's world behind the
/// controller's boundary, and the run with its safety supervisor. A rig's RigHardware makes one.
class HardwareSetup {
 public:
  virtual ~HardwareSetup() = default;

  /// Whether `key` is one of the robot's keys (the rest of a rig file is the controller's).
  virtual bool HasKey(std::string_view key) const = 0;
  virtual config::KeyAssignment SetValue(std::string_view key, std::string_view value) = 0;
  /// Every robot key with its value ("" = unset) and whether the integrator must give it.
  virtual std::vector<config::KeyInfo> KeyInfos() const = 0;
  /// Takes over what follows from the controller's config (the drive's mode, the period) and
  /// returns every violated rule and every required value still unset, one sentence each naming
  /// the key. Opens nothing.
  virtual std::vector<std::string> Problems(const diagrams::RigConfig& controller) = 0;
  /// The addresses that this machine cannot reach, found without sending anything on the bus.
  virtual std::vector<std::string> ReachabilityProblems() const = 0;
  /// One line for the start message: the bus, the sensor, the pacing.
  virtual std::string Describe() const = 0;
  /// Every robot key with its value, for summary.json.
  virtual nlohmann::json KeysJson() const = 0;
  /// The controller's period the robot ticks at [s].
  virtual double period() const = 0;

  /// Opens the transports (sends nothing on the bus); on a transport of the caller's (tests).
  virtual void Open() = 0;
  virtual void Open(std::unique_ptr<hardware::can::CanTransport> bus) = 0;
  /// The robot's world (after Open()), with the ports of the rig's simulated world.
  virtual std::unique_ptr<systems::Diagram> BuildWorld() = 0;
  /// The robot's own trajectory columns besides the rig's (drive state, sensor age, …).
  virtual void AddTrajectoryColumns(const diagrams::ClosedLoop& loop,
                                    systems::Logger* log) const = 0;
  /// The pre-flight check, the start-up, the control loop and the stop on `loop` (the rig's
  /// controller against BuildWorld()); see hardware::rig::JointRig::Run.
  virtual hardware::rig::RigRunReport Run(const diagrams::ClosedLoop& loop,
                                          const diagrams::RigConfig& controller, bool reset_fault,
                                          hardware::rig::RigTickObserver* observer,
                                          hardware::realtime::StopRequest* stop) = 0;
  /// The pre-flight check alone (`--dry-run`); a request on `stop` ends it in its phase.
  virtual hardware::rig::PreflightReport Preflight(const diagrams::RigConfig& controller,
                                                   bool reset_fault,
                                                   hardware::realtime::StopRequest* stop) = 0;
  /// Leaves the robot safe and closes the transports; never throws.
  virtual void Close() = 0;
};

/// One parameter the predicted stability margin of a hardware run sweeps (study::StabilityMargin):
/// a numeric controller key and the bracket [low, high] its boundary is searched in, around the
/// configured value, bisected in log(value) (positive keys) or linearly.
struct MarginKey {
  std::string key;
  double low = 0.0, high = 0.0;
  bool log = true;
};

/// A rig's robot (RigDefinition::hardware()).
class RigHardware {
 public:
  virtual ~RigHardware() = default;
  /// A setup with every value the integrator must give unset.
  virtual std::unique_ptr<HardwareSetup> NewSetup() const = 0;
  /// Controller keys that describe only the simulated world (the human, the plant, the sensor
  /// model, the integrator): the robot has its own, so a rig file that sets them is told (the
  /// same file can serve the emulator), not refused.
  virtual bool IsWorldKey(std::string_view key) const = 0;

  /// The robot's timing in the rig's simulated model, for the predicted stability margin: makes
  /// `config`'s timing constant (a linearisation needs one tick map: a varying latency is left
  /// out) and, given a measured command latency [s], puts it in. Returns what it changed, one
  /// sentence each. Throws UsageError naming `flag` for a latency the model cannot hold. The
  /// default has no timing model: nothing to change, and a measured latency is refused.
  virtual std::vector<std::string> SetModelTiming(diagrams::RigConfig* /*config*/,
                                                  std::optional<double> command_latency,
                                                  const std::string& flag) const {
    if (command_latency)
      throw UsageError(flag + ": this rig's simulated model has no command latency to set");
    return {};
  }
  /// The rig's own keys the predicted margin sweeps, besides the law's gain and controller.period
  /// (its timing, its documented boundaries), with their brackets at `config`. Default: none.
  virtual std::vector<MarginKey> MarginKeys(const diagrams::RigConfig& /*config*/) const {
    return {};
  }
};

}  // namespace forcesync::study
