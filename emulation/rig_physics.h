#pragma once

#include <span>
#include <string_view>

#include "emulation/devices/drive_physics.h"
#include "emulation/emulator_event_log.h"
#include "hardware/netft/netft_calibration.h"
#include "plants/epos2_motion_regulator.h"
#include "systems/simulation/simulation_status.h"

namespace forcesync::emulation {

/// The simulated world behind a RigEmulator: one joint per emulated EPOS2 node on the bus (node i
/// steps and measures joint(i), a devices::DrivePhysics) and the load the Net F/T box reads.
/// Implementations: WristRigPhysics (one joint, the wrist of `simulate --rig wrist`),
/// SimulatedArmPhysics (two joints, the arm of `simulate --rig arm`).
///
/// The emulator's loop, on every pass: every node's AdvancePhysics(now) (each node hands its
/// joint the demand of its power stage over the time since the last pass; a world with several
/// joints advances once every joint has been stepped, under all their demands), then every
/// node's frames and timers (a SYNC reads the world at now), then the box (SensorWrench()).
///
/// Clock: the world's time starts at 0 at Start() and advances only by the joints' steps after
/// it; before, the joints are held where they are and only their demands are recorded.
/// A step the world cannot complete latches in status(). Called from the emulator's thread only.
class RigPhysics {
 public:
  /// One number a live view publishes of the world (study::ServeEmulatorLive).
  struct LiveField {
    std::string_view name;
    std::string_view unit;
  };

  virtual ~RigPhysics() = default;
  /// How many joints, i.e. emulated EPOS2 nodes (≥ 1).
  virtual int joints() const = 0;
  /// The joint node i drives, 0 ≤ i < joints().
  virtual devices::DrivePhysics& joint(int i) = 0;

  /// The world's clock starts (idempotent).
  virtual void Start() = 0;
  virtual bool started() const = 0;
  /// The world's time [s] since Start().
  virtual double time() const = 0;
  /// ok() unless a step failed (then the world is frozen).
  virtual const systems::SimulationStatus& status() const = 0;
  /// The (period, offset) [s] of the drives' motion regulators (the ticks a SYNC's setpoint is
  /// read at), for the log's "sync_to_tick_us".
  virtual const plants::Epos2MotionRegulatorSettings& regulator() const = 0;

  /// What the Net F/T transducer reads now, in its own frame [N, N m] (the box calibrates and
  /// saturates it).
  virtual hardware::netft::NetFtWrench SensorWrench() const = 0;

  /// The world's fields of the log's "world" "start" line (after "why").
  virtual void LogStart(EmulatorEventLog::Line& line) const = 0;
  /// The world's fields of a "world" "state" line (after world_t, before drift_us).
  virtual void LogState(EmulatorEventLog::Line& line) const = 0;
  /// The load in the world's own terms when the master biases the box ("rdt-bias").
  virtual void LogSensorLoad(EmulatorEventLog::Line& line) const = 0;
  /// The box's axes that read the load, as sent ("rdt-records").
  virtual void LogSensorAxes(EmulatorEventLog::Line& line) const = 0;

  /// The fields of a live view, and their values now (out.size() == live_fields().size()).
  virtual std::span<const LiveField> live_fields() const = 0;
  virtual void LiveValues(std::span<double> out) const = 0;
};

/// The motion regulator's demand kind for a drive's demand (power off, position, velocity,
/// current).
plants::Epos2DemandKind DemandKindOf(devices::DriveDemand::Kind kind);

/// "power-off", "position", "velocity", "current".
std::string_view DemandName(devices::DriveDemand::Kind kind);

}  // namespace forcesync::emulation
