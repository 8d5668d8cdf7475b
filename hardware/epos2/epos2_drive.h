#pragma once

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "hardware/canopen/canopen_master.h"
#include "hardware/epos2/cia402.h"
#include "hardware/epos2/epos2_config.h"
#include "hardware/epos2/epos2_operation.h"
#include "hardware/epos2/epos2_pdo_layout.h"
#include "hardware/epos2/epos2_units.h"

namespace forcesync::hardware::epos2 {

/// A failure of the drive's start-up or of a blocking state change: the message names the node,
/// the object (index:sub-index) where one is involved, and the cause; `sdo_abort_code` is the
/// SDO abort code behind it (0 if none).
class Epos2Error : public std::runtime_error {
 public:
  explicit Epos2Error(const std::string& what, std::uint32_t sdo_abort_code = 0)
      : std::runtime_error(what), sdo_abort_code(sdo_abort_code) {}
  std::uint32_t sdo_abort_code;
};

/// The newest values the drive sent by TPDO, decoded into joint-side SI units (and raw).
struct Epos2Feedback {
  double position_rad = 0;    ///< 0x6064, joint angle
  double velocity_rad_s = 0;  ///< 0x606C, joint velocity
  double current_a = 0;       ///< 0x6078, motor current (joint sign convention)
  double torque_nm = 0;       ///< current · k_t · ratio · efficiency, at the joint
  std::int32_t position_counts = 0;
  std::int32_t velocity_rpm = 0;
  std::int16_t current_ma = 0;
  std::uint16_t statusword = 0;
  Cia402State state = Cia402State::kUnknown;
  /// CanOpenMaster::syncs_sent() when TPDO1 (position, velocity) / TPDO2 (statusword, current)
  /// arrived: a TPDO stamped k answers SYNC k.
  std::uint64_t motion_sync = 0;
  std::uint64_t status_sync = 0;
  std::chrono::steady_clock::time_point motion_time{};
  std::chrono::steady_clock::time_point status_time{};
  std::uint64_t motion_count = 0;  ///< TPDO1s received
  std::uint64_t status_count = 0;  ///< TPDO2s received
  std::uint64_t short_pdos = 0;    ///< TPDOs shorter than their mapping (ignored)
};

/// Progress of a requested 402 state change (RequestOperationEnabled() and friends).
struct Epos2Transition {
  enum class Status : std::uint8_t { kIdle, kInProgress, kSucceeded, kFailed };
  Status status = Status::kIdle;
  Cia402State target = Cia402State::kUnknown;
  const char* failure = "";  ///< why it failed (static text)
  std::chrono::steady_clock::time_point started{};
};

/// One maxon EPOS2 on a CANopen bus, driven as CiA 402 and the EPOS2 firmware specification
/// prescribe, in joint-side SI units.
///
/// Start-up (blocking, throws Epos2Error; for the program's set-up phase; each is an
/// Epos2Operation run to its end, for callers whose own loop must stay in charge):
///   Configure()        NMT reset communication, wait for boot-up, check the identity (device type
///                      0x00020192, vendor 0xFB) and the encoder resolution (0x2210:01), write
///                      every object of Epos2StartupWrites() and read each back, configure the
///                      PDOs;
///   StartOperational() NMT start, wait until the heartbeat reports operational;
///   Enable()           402 shutdown → switch on → enable operation, producing SYNCs itself, with
///                      a hold setpoint (position modes: the actual position) so the joint does
///                      not move;  Disable(), ResetFault(), Stop() likewise.
///
/// Real time (non-blocking, allocation-free; one tick of a 1 kHz loop):
///   master.Poll(now)   drains frames: TPDOs land in feedback();
///   drive.Update(now)  advances a requested state change, counts missed cycles;
///   drive.feedback()   the TPDOs that answered the previous SYNC (feedback_fresh());
///   drive.SendSetpoint(value)  RPDO1, applied by the drive at the next SYNC;
///   master.SendSync()  the drive applies the setpoint and answers with TPDO1/TPDO2.
///   RequestQuickStop() etc. send the controlword by RPDO2 at once (applied on arrival).
///
/// Safety: the drive consumes the master's heartbeat (0x1016) and faults by itself when it stops;
/// the master consumes the drive's (0x1017) and reports its loss (CanOpenMaster events and
/// node_status()). A supervisor reads feedback().state, master.node_status(node_id()) and the
/// master's EMCY events, none of which blocks.
class Epos2Drive final : public canopen::PdoListener {
 public:
  using Clock = std::chrono::steady_clock;

  /// Validates `config` (std::invalid_argument naming every bad value, and a master heartbeat
  /// that the drive could not consume: it must be on and shorter than master_heartbeat_timeout).
  /// Adds the node to `master` (heartbeat consumer time = drive_heartbeat_timeout) and subscribes
  /// to its TPDOs. `master` must outlive the drive.
  Epos2Drive(canopen::CanOpenMaster& master, const Epos2Config& config);
  ~Epos2Drive() override;
  Epos2Drive(const Epos2Drive&) = delete;
  Epos2Drive& operator=(const Epos2Drive&) = delete;

  // ---- start-up (blocking: Epos2Operation kBootWait + kConfiguration + kPdoMapping, …) ----
  void Configure();
  void StartOperational();
  void Enable();
  void Disable();
  /// From Fault (or fault reaction active) to switch on disabled: bit 7 of the controlword 0 → 1.
  void ResetFault();
  /// Disable(), then NMT enter pre-operational (PDOs stop).
  void Stop();

  // ---- real time (non-blocking) ----
  /// The setpoint in the configured mode, joint side: rad (position, profile position), rad/s
  /// (velocity), N m (current mode: converted to motor current with k_t, ratio, efficiency).
  /// False (nothing sent) for a non-finite value, one the mode's setting value cannot hold, or a
  /// refused frame; rejected_setpoints() counts them.
  bool SendSetpoint(double value);
  /// Current mode only: the motor current [A] (joint sign convention).
  bool SendCurrentSetpoint(double current_a);
  /// The raw setting value (qc, rpm or mA), range-checked against its type.
  bool SendRawSetpoint(std::int64_t raw);
  void RequestOperationEnabled(Clock::time_point now);
  void RequestDisableVoltage(Clock::time_point now);
  /// Quick stop: the drive brakes on its quick stop ramp (0x6085), then switches off.
  void RequestQuickStop(Clock::time_point now);
  void RequestFaultReset(Clock::time_point now);
  /// Profile position mode, in operation enabled: move to `target_rad` with the configured
  /// profile (new set-point handshake of controlword bit 4 / statusword bit 12, done by Update()).
  bool StartProfileMove(double target_rad, Clock::time_point now);
  bool profile_move_active() const { return profile_phase_ != ProfilePhase::kIdle; }
  /// The last move's target was reached (statusword bit 10 after the handshake).
  bool profile_target_reached() const;

  void Update(Clock::time_point now);

  const Epos2Feedback& feedback() const { return feedback_; }
  Cia402State state() const { return feedback_.state; }
  const Epos2Transition& transition() const { return transition_; }
  /// TPDO1 answered the newest SYNC (call after master.Poll, before the next SendSync).
  bool feedback_fresh() const;
  /// SYNCs whose TPDO1 had not arrived when Update() next ran.
  std::uint64_t missed_cycles() const { return missed_cycles_; }
  std::uint64_t rejected_setpoints() const { return rejected_setpoints_; }
  std::uint16_t last_controlword() const { return last_controlword_; }

  std::uint8_t node_id() const { return config_.node_id; }
  const Epos2Config& config() const { return config_; }
  const Epos2Units& units() const { return units_; }
  const Epos2PdoLayout& layout() const { return layout_; }

  void OnPdo(const can::CanFrame& frame, Clock::time_point now) override;

 private:
  // The start-up operations drive the drive's state changes and its feedback.
  friend class Epos2Operation;
  enum class ProfilePhase : std::uint8_t { kIdle, kTargetSent, kAwaitAck, kMoving };
  bool SendControlword(std::uint16_t cw);
  void StartTransition(Cia402State target, Clock::time_point now);
  void Fail(const char* why);
  bool SendHoldSetpoint();
  // Feedback of an earlier start is not the drive's now (NMT start: the PDOs begin afresh).
  void ForgetFeedback();
  // `kind` run to its end (the blocking start-up); Epos2Error if it fails.
  void Run(Epos2Operation::Kind kind);
  std::string Where() const;

  canopen::CanOpenMaster& master_;
  Epos2Config config_;
  Epos2Units units_;
  Epos2PdoLayout layout_;
  std::int64_t setpoint_min_;
  std::int64_t setpoint_max_;
  Epos2Feedback feedback_;
  Epos2Transition transition_;
  bool fault_reset_pending_ = false;
  std::uint16_t last_controlword_ = 0;
  std::uint64_t cw_sync_ = 0;  // syncs_sent() when the last controlword went out
  std::uint64_t checked_sync_ = 0;
  std::uint64_t missed_cycles_ = 0;
  std::uint64_t rejected_setpoints_ = 0;
  ProfilePhase profile_phase_ = ProfilePhase::kIdle;
  std::uint64_t profile_sync_ = 0;
  bool profile_reached_ = false;
};

}  // namespace forcesync::hardware::epos2
