#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "hardware/canopen/sdo_sequence.h"
#include "hardware/epos2/cia402.h"

namespace forcesync::hardware::epos2 {

class Epos2Drive;

/// One start-up or shut-down step of an Epos2Drive that takes time, carried out without blocking
/// so that the caller's loop stays in charge of its timers, its other devices and its stop
/// requests (the blocking Configure(), StartOperational(), Enable(), Disable() and ResetFault()
/// are these operations run to their end by the master's RunUntil):
///
///   kBootWait       NMT reset communication, then the boot-up message (boot_timeout);
///   kConfiguration  the identity (device type 0x00020192, maxon's vendor id, the encoder lines of
///                   the configuration) read and checked, then every object of
///                   Epos2ConfigurationWrites() written and read back;
///   kPdoMapping     the PDOs of Epos2PdoWrites(), each write read back;
///   kOperational    NMT start, then the heartbeat reporting operational (boot_timeout);
///   kEnable, kDisable, kFaultReset
///                   the 402 state changes, the operation producing the SYNCs
///                   (startup_sync_period) with a hold setpoint, as the drive's Request*() and
///                   Update() need: first the drive's TPDO1 and TPDO2, then the transition (each
///                   within state_transition_timeout + 100 ms).
///
///   Epos2Operation op(drive, Epos2Operation::Kind::kBootWait);
///   op.Begin(now);
///   while (op.Step(now) == Epos2Operation::Status::kInProgress) {
///     // wait on the bus fd until min(master.NextDeadline(), op.wake_at()), master.Poll(now);
///     // a stop request may end the loop here: the operation is then simply not stepped again.
///   }
///
/// Step(now) is called whenever the master has polled and at the latest at wake_at() (the next
/// SYNC of a 402 operation, or the operation's own timeout); it never blocks. A failure ends the
/// operation with error(): the sentence Epos2Error carries (node, object, cause) and the SDO
/// abort code behind it.
class Epos2Operation {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Kind : std::uint8_t {
    kBootWait,
    kConfiguration,
    kPdoMapping,
    kOperational,
    kEnable,
    kDisable,
    kFaultReset
  };
  static std::string_view KindName(Kind kind);
  enum class Status : std::uint8_t { kIdle, kInProgress, kDone, kFailed };

  /// `drive` must outlive the operation.
  Epos2Operation(Epos2Drive& drive, Kind kind);
  ~Epos2Operation();
  Epos2Operation(const Epos2Operation&) = delete;
  Epos2Operation& operator=(const Epos2Operation&) = delete;

  void Begin(Clock::time_point now);
  Status Step(Clock::time_point now);
  /// When Step() must be called again at the latest (Clock::time_point::max(): only when the
  /// master polls).
  Clock::time_point wake_at() const;

  Kind kind() const { return kind_; }
  Status status() const { return status_; }
  const std::string& error() const { return error_; }
  std::uint32_t sdo_abort_code() const { return abort_code_; }

 private:
  void Fail(std::string why, std::uint32_t abort_code = 0);
  Status StepTransition(Clock::time_point now);
  void RequestTransition(Clock::time_point now);
  std::string What() const;

  Epos2Drive& drive_;
  Kind kind_;
  Status status_ = Status::kIdle;
  std::string error_;
  std::uint32_t abort_code_ = 0;
  Clock::time_point deadline_ = Clock::time_point::max();
  std::uint64_t boots_ = 0;                         // kBootWait: boot-ups before the reset
  std::unique_ptr<canopen::SdoSequence> sequence_;  // kConfiguration, kPdoMapping
  // The 402 kinds: waiting for the first TPDOs, then for the transition; the SYNC cycle.
  bool transition_requested_ = false;
  Clock::time_point next_cycle_{};
};

}  // namespace forcesync::hardware::epos2
