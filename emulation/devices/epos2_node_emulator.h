#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <string_view>

#include "emulation/devices/drive_physics.h"
#include "hardware/can/can_transport.h"
#include "hardware/canopen/heartbeat_consumer.h"
#include "hardware/canopen/nmt.h"
#include "hardware/canopen/object_dictionary.h"
#include "hardware/canopen/sdo_server.h"
#include "hardware/epos2/cia402.h"
#include "hardware/epos2/epos2_config.h"
#include "hardware/epos2/epos2_units.h"

namespace forcesync::emulation::devices {

namespace can = hardware::can;
namespace canopen = hardware::canopen;
namespace epos2 = hardware::epos2;

/// Identity and units of the emulated node.
struct Epos2EmulatorConfig {
  std::uint8_t node_id = 1;  ///< 1..127
  /// Converts the joint's SI values to the drive's counts, rpm and mA (the same conversions the
  /// master uses; the encoder lines are also the default of 0x2210:01).
  epos2::Epos2UnitConfig units;
  std::string device_name = "EPOS2 70/10";   ///< 0x1008 (VISIBLE_STRING, read by segmented upload)
  std::uint32_t product_code = 0x00000000;   ///< 0x1018:02 (not the real product's code)
  std::uint32_t serial_number = 0x00000001;  ///< 0x1018:04
  /// SDO requests silently dropped from the start (the "SDO silence" knob, also SetSdoSilent).
  bool sdo_silent = false;
};

/// One protocol event of the emulator, for its log (the lead writes them as JSON lines).
struct Epos2EmulatorEvent {
  std::chrono::steady_clock::time_point time{};
  /// What happened: "boot-up", "nmt", "sdo-upload", "sdo-download", "sdo-abort", "sdo-ignored",
  /// "rpdo", "rpdo-refused", "sync", "tpdo", "heartbeat-stopped", "master-heartbeat-lost",
  /// "402-state", "fault", "fault-reset", "emcy", "mode", "profile-target", "knob".
  std::string_view kind;
  std::uint8_t node = 0;
  canopen::ObjectAddress address{};  ///< the object of an SDO, or the PDO's COB-ID in .index
  std::int64_t value = 0;            ///< the value written/read, or the new state/mode
  std::uint32_t code = 0;            ///< SDO abort code or EMCY error code
  std::string detail;                ///< a readable sentence (empty for the 1 kHz SYNC/PDO events)
};

/// What the emulator looks like from outside right now (thread-safe copy).
struct Epos2EmulatorSnapshot {
  bool powered = false;
  canopen::NmtState nmt_state = canopen::NmtState::kBootUp;
  epos2::Cia402State state = epos2::Cia402State::kNotReadyToSwitchOn;
  std::uint16_t statusword = 0;
  std::uint16_t controlword = 0;
  std::int8_t mode = 0;
  DriveDemand demand;
  DriveMeasurement measurement;
  std::uint16_t last_error_code = 0;
  std::uint64_t faults = 0;
  std::uint64_t syncs = 0;
  std::uint64_t rpdos = 0;
  std::uint64_t tpdos = 0;
  std::uint64_t sdo_requests = 0;
  std::uint64_t sdo_ignored = 0;
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t emcys_sent = 0;
  bool heartbeat_stopped = false;      ///< its own heartbeat (knob)
  bool master_heartbeat_lost = false;  ///< the consumed heartbeat timed out
};

/// Plays one maxon EPOS2 on a CanTransport, protocol side, around a DrivePhysics joint:
/// - object dictionary: the EPOS2 objects this library uses (types, access rights, ranges);
///   SDO aborts for unknown objects (0x06020000 / 0x06090011), wrong length (0x06070012/13),
///   read-only (0x06010002), out of range (0x06090030/31/32), and the EPOS2's 0x0F00FFC0 "wrong
///   NMT state" for PDO parameter writes while operational;
/// - NMT (boot-up message on power-on and resets; pre-operational / operational / stopped; PDOs
///   only when operational, SDO not when stopped); SDO server, expedited and segmented;
/// - PDOs exactly as mapped by the master, with CiA 301's rules (mapping refused with 0x06010000
///   while the PDO is valid or its count is not 0; unknown or unmappable objects 0x06020000 /
///   0x06040041; more than 64 bits 0x06040042); synchronous RPDOs are applied, and synchronous
///   TPDOs sent, on SYNC; asynchronous ones on arrival / on change;
/// - heartbeat producer (0x1017) and consumer (0x1016): when the consumed heartbeat stops for the
///   consumer time, it faults with EMCY 0x8130 and switches the power stage off;
/// - the CiA 402 state machine as the EPOS2 firmware runs it (quick stop: ramp on 0x6085, then
///   switch on disabled; fault: ramp, then fault; fault reset on the rising edge of bit 7), with
///   position (−1), velocity (−2), current (−3) and profile position (1) modes; a position-mode
///   following error beyond 0x6065 faults with 0x8611;
/// - fault knobs: StopHeartbeat, InjectFault (EMCY + fault with a chosen code at a time),
///   SetSdoSilent, SetResponseLatency (SDO responses and TPDOs).
/// Every protocol event goes to the log callback (called from Poll's thread, with the emulator
/// locked: it must not call back into the emulator).
///
/// Event-driven like the master: Poll(now) serves frames and timers, NextDeadline() says when to
/// call it again; Run() is that loop for a thread of its own. All public functions are
/// thread-safe (one mutex).
class Epos2NodeEmulator {
 public:
  using Clock = std::chrono::steady_clock;
  using Log = std::function<void(const Epos2EmulatorEvent&)>;

  /// std::invalid_argument for a bad node id or unit configuration. `bus` and `physics` must
  /// outlive the emulator.
  Epos2NodeEmulator(can::CanTransport& bus, const Epos2EmulatorConfig& config,
                    DrivePhysics& physics, Log log = {});
  ~Epos2NodeEmulator();

  /// Power on: initialisation, boot-up message, pre-operational. The first Poll() does it too.
  void PowerOn(Clock::time_point now);
  void Poll(Clock::time_point now);
  Clock::time_point NextDeadline() const;
  /// Polls until `stop` is requested, sleeping on the bus fd and the next deadline.
  void Run(std::stop_token stop);

  // ---- fault knobs ----
  /// The node's own heartbeat stops at `at` (its heartbeat consumers then see it lost).
  void StopHeartbeat(Clock::time_point at);
  void ResumeHeartbeat();
  /// At `at`: EMCY with `error_code` and the 402 fault (power stage off after the fault reaction).
  void InjectFault(std::uint16_t error_code, Clock::time_point at);
  /// SDO requests are dropped without an answer (the master's SDO client times out).
  void SetSdoSilent(bool silent);
  /// SDO responses and TPDOs leave this much later (≥ 0).
  void SetResponseLatency(Clock::duration latency);

  Epos2EmulatorSnapshot Snapshot() const;
  /// An object's value (tests; std::out_of_range for an unknown object).
  std::int64_t ObjectValue(canopen::ObjectAddress address) const;

 private:
  struct Pdo;
  void PowerOnLocked(Clock::time_point now);
  void HandleFrame(const can::CanFrame& f, Clock::time_point now);
  void HandleNmt(canopen::NmtCommand c, Clock::time_point now);
  void HandleSdo(const can::CanFrame& f, Clock::time_point now);
  void HandleSync(Clock::time_point now);
  void HandleRpdo(Pdo& pdo, const can::CanFrame& f, Clock::time_point now);
  void ApplyRpdo(Pdo& pdo, const can::CanFrame& f, Clock::time_point now);
  void SendTpdo(Pdo& pdo, Clock::time_point now);
  bool BuildTpdo(const Pdo& pdo, can::CanFrame* f) const;
  void Advance(Clock::time_point now);
  void UpdateActuals();
  void UpdateDemand();
  void SetState(epos2::Cia402State s, Clock::time_point now, const char* why);
  void EnterFault(std::uint16_t code, Clock::time_point now, const std::string& why);
  void SendEmcy(std::uint16_t code, std::uint8_t error_register, Clock::time_point now);
  void OnControlword(std::uint16_t cw, Clock::time_point now);
  std::uint32_t CheckWrite(const canopen::ObjectEntry& e, std::int64_t v);
  void OnWritten(const canopen::ObjectEntry& e);
  void ResolvePdos();
  void ConfigureHeartbeatConsumer();
  void Send(const can::CanFrame& f, bool response, Clock::time_point now);
  void LogEvent(Clock::time_point t, std::string_view kind, canopen::ObjectAddress a = {},
                std::int64_t value = 0, std::uint32_t code = 0, std::string detail = {});
  std::uint16_t Statusword() const;
  void BuildDictionary();

  mutable std::mutex mutex_;
  can::CanTransport& bus_;
  Epos2EmulatorConfig config_;
  epos2::Epos2Units units_;
  DrivePhysics& physics_;
  Log log_;
  canopen::ObjectDictionary od_;
  canopen::SdoServer sdo_;
  std::vector<Pdo> rpdos_;
  std::vector<Pdo> tpdos_;

  bool powered_ = false;
  canopen::NmtState nmt_ = canopen::NmtState::kBootUp;
  epos2::Cia402State state_ = epos2::Cia402State::kNotReadyToSwitchOn;
  std::uint16_t controlword_ = 0;
  DriveDemand demand_;
  Clock::time_point last_advance_{};
  Clock::time_point now_{};  // time of the event being handled (for hooks)
  // Ramps and the profile generator, joint side.
  double ramp_velocity_ = 0;
  double profile_position_ = 0;
  double profile_velocity_ = 0;
  double profile_target_ = 0;
  bool profile_moving_ = false;
  bool setpoint_acknowledged_ = false;
  double averaged_velocity_ = 0;
  double averaged_current_ = 0;

  // Heartbeats.
  Clock::time_point next_heartbeat_{};
  std::optional<Clock::time_point> heartbeat_stop_at_;
  bool heartbeat_stopped_ = false;
  std::uint8_t consumer_node_ = 0;
  std::optional<canopen::HeartbeatConsumer> consumer_;
  bool master_heartbeat_lost_ = false;

  // Knobs.
  std::optional<std::pair<std::uint16_t, Clock::time_point>> injected_fault_;
  bool sdo_silent_ = false;
  Clock::duration latency_{};
  std::deque<std::pair<Clock::time_point, can::CanFrame>> delayed_;

  // Counters.
  std::uint16_t last_error_code_ = 0;
  std::uint64_t faults_ = 0, syncs_ = 0, rpdos_received_ = 0, tpdos_sent_ = 0, sdo_requests_ = 0,
                sdo_ignored_ = 0, heartbeats_sent_ = 0, emcys_sent_ = 0;
};

}  // namespace forcesync::emulation::devices
