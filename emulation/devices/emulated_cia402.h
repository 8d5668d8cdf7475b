#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "emulation/devices/drive_physics.h"
#include "emulation/devices/emulated_emcy.h"
#include "emulation/devices/emulated_node_link.h"
#include "hardware/canopen/object_dictionary.h"
#include "hardware/epos2/cia402.h"
#include "hardware/epos2/epos2_config.h"
#include "hardware/epos2/epos2_units.h"

namespace forcesync::emulation::devices {

namespace epos2 = hardware::epos2;

/// The CiA 402 device control of an emulated EPOS2 — its state machine and modes of operation, as
/// the firmware runs them — and the power stage's demand on the joint (a DrivePhysics).
///
/// State machine (OnControlword, on every write of 0x6040 — by SDO or RPDO): transitions 2–12 and
/// 15; "switch on + enable operation" (0x0F) from ready to switch on goes straight to operation
/// enabled; quick stop brakes on 0x6085 and then goes to switch on disabled (quick stop option
/// code 2); a fault (EnterFault: a following error, a lost heartbeat, a short RPDO, the knob)
/// raises its EMCY and brakes on the same ramp (fault reaction active), then goes to fault; fault
/// reset on the rising edge of bit 7 only, with EMCY 0x0000 and `on_fault_reset`.
/// Modes (0x6060, OnModeWritten): position (0x2062 followed; a following error beyond 0x6065
/// faults with 0x8611), velocity (0x206B), current (0x2030, clamped to 0x6410:02), profile
/// position (a trapezoidal profile from 0x6081/0x6083/0x6084 to 0x607A, the new-set-point
/// handshake of controlword bit 4 / statusword bit 12, target reached bit 10).
/// Advance(now) steps the physics to `now` in steps of at most 1 ms (the EPOS2's position and
/// velocity loop) under the demand of that instant — power off, follow θ_d, follow θ̇_d, drive i_d
/// — then UpdateActuals() writes what the encoder and current sensor read (0x6064, 0x606C,
/// 0x6078, the 5 Hz / 50 Hz averages 0x2028 / 0x2027, the demands) and the statusword.
/// Logged: "402-state", "fault", "fault-reset", "mode", "profile-target". Not thread-safe.
class EmulatedCia402 {
 public:
  using Clock = std::chrono::steady_clock;

  /// `od`, `physics` and `emcy` must outlive it; `units` convert the joint's SI values.
  EmulatedCia402(EmulatedNodeLink& link, canopen::ObjectDictionary& od,
                 const epos2::Epos2UnitConfig& units, DrivePhysics& physics, EmulatedEmcy& emcy);

  /// The end of the initialisation: not ready to switch on → switch on disabled (transitions 0,
  /// 1); a reset of the communication alone leaves the state as it was. The physics' clock
  /// starts at `now`.
  void PowerOn(Clock::time_point now);
  /// NMT reset node: the application restarts (controlword 0, not ready to switch on).
  void ResetApplication();

  void OnControlword(std::uint16_t controlword, Clock::time_point now);
  void OnModeWritten(std::int64_t mode, Clock::time_point now);
  /// A mode's setting value (0x2062, 0x206B, 0x2030) was written: the demand follows.
  void OnSetpointWritten() { UpdateDemand(); }
  void EnterFault(std::uint16_t code, Clock::time_point now, const std::string& why);

  void Advance(Clock::time_point now);
  void UpdateActuals();
  /// While the power stage is on, the next 1 ms step is due then; otherwise max().
  Clock::time_point next_step() const;

  void set_on_fault_reset(std::function<void()> f) { on_fault_reset_ = std::move(f); }

  epos2::Cia402State state() const { return state_; }
  std::uint16_t statusword() const;
  std::uint16_t controlword() const { return controlword_; }
  std::int8_t mode() const;
  const DriveDemand& demand() const { return demand_; }
  std::uint64_t faults() const { return faults_; }

 private:
  epos2::Epos2Mode display_mode() const;
  void UpdateDemand();
  void SetState(epos2::Cia402State s, Clock::time_point now, const char* why);
  void StepProfile(double h);

  EmulatedNodeLink& link_;
  canopen::ObjectDictionary& od_;
  epos2::Epos2UnitConfig unit_config_;
  epos2::Epos2Units units_;
  DrivePhysics& physics_;
  EmulatedEmcy& emcy_;
  std::function<void()> on_fault_reset_;

  epos2::Cia402State state_ = epos2::Cia402State::kNotReadyToSwitchOn;
  std::uint16_t controlword_ = 0;
  DriveDemand demand_;
  Clock::time_point last_advance_{};
  // Ramps and the profile generator, joint side.
  double ramp_velocity_ = 0;
  double profile_position_ = 0;
  double profile_velocity_ = 0;
  double profile_target_ = 0;
  bool profile_moving_ = false;
  bool setpoint_acknowledged_ = false;
  double averaged_velocity_ = 0;
  double averaged_current_ = 0;
  std::uint64_t faults_ = 0;
};

}  // namespace forcesync::emulation::devices
