#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <stop_token>
#include <utility>

#include "emulation/devices/drive_physics.h"
#include "emulation/devices/emulated_cia402.h"
#include "emulation/devices/emulated_emcy.h"
#include "emulation/devices/emulated_heartbeats.h"
#include "emulation/devices/emulated_nmt.h"
#include "emulation/devices/emulated_node_link.h"
#include "emulation/devices/emulated_pdos.h"
#include "emulation/devices/emulated_sdo_server.h"
#include "emulation/devices/epos2_emulator_config.h"
#include "hardware/can/can_transport.h"
#include "hardware/canopen/nmt.h"
#include "hardware/epos2/cia402.h"

namespace forcesync::emulation::devices {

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

/// Plays one maxon EPOS2 on a CanTransport, protocol side, around a DrivePhysics joint, composed
/// of one class per protocol service (each documented and tested on its own):
/// - EmulatedNmt: boot-up on power-on and resets; pre-operational / operational / stopped;
/// - EmulatedSdoServer: the EPOS2's object dictionary (types, access rights, ranges, value
///   rules) and its SDO server, expedited and segmented (none while stopped);
/// - EmulatedPdos: SYNC and the PDOs exactly as mapped, with CiA 301's mapping rules and the
///   EPOS2's "wrong NMT state" (PDOs only while operational);
/// - EmulatedHeartbeats: producer (0x1017) and consumer (0x1016): when the consumed heartbeat
///   stops for the consumer time, the node faults with EMCY 0x8130 (power stage off);
/// - EmulatedEmcy: the error register, the error history and the EMCY frames;
/// - EmulatedCia402: the CiA 402 state machine as the firmware runs it, the modes (position,
///   velocity, current, profile position) and the power stage's demand on the joint.
/// This class routes the bus's frames to them (NMT, SYNC, SDO, the watched heartbeat, RPDOs while
/// operational), carries out the NMT resets across them (reset communication: 0x1000–0x1FFF to
/// their defaults; reset node: the whole dictionary and the 402 application), serves their timers
/// and holds the fault knobs: StopHeartbeat, InjectFault (EMCY + fault with a chosen code at a
/// time), SetSdoSilent, SetResponseLatency (SDO responses and TPDOs).
/// Every protocol event goes to the log callback (called from Poll's thread, with the emulator
/// locked: it must not call back into the emulator).
///
/// Event-driven like the master: Poll(now) serves frames and timers, NextDeadline() says when to
/// call it again; Run() is that loop for a thread of its own. All public functions are
/// thread-safe (one mutex).
class Epos2NodeEmulator {
 public:
  using Clock = std::chrono::steady_clock;
  using Log = EmulatedNodeLink::Log;

  /// std::invalid_argument for a bad node id or unit configuration. `bus` and `physics` must
  /// outlive the emulator.
  Epos2NodeEmulator(can::CanTransport& bus, const Epos2EmulatorConfig& config,
                    DrivePhysics& physics, Log log = {});
  ~Epos2NodeEmulator();
  Epos2NodeEmulator(const Epos2NodeEmulator&) = delete;
  Epos2NodeEmulator& operator=(const Epos2NodeEmulator&) = delete;

  /// Power on: initialisation, boot-up message, pre-operational. The first Poll() does it too.
  void PowerOn(Clock::time_point now);
  /// Brings the joint up to `now` (powering on first if needed): the power stage's demand over
  /// the time since the last call, handed to the DrivePhysics, and the actual values updated.
  /// Poll() starts with it; a host whose nodes share one world (several joints of one arm) calls it
  /// for every node before polling any, so that the world has advanced under every node's demand
  /// before a SYNC reads it.
  void AdvancePhysics(Clock::time_point now);
  /// AdvancePhysics(now), then the frames and the timers due at `now`.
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
  void PowerOnLocked(Clock::time_point now);
  void HandleFrame(const can::CanFrame& f, Clock::time_point now);
  void Reset(EmulatedNmt::Reset reset, Clock::time_point now);
  void HandleSync(Clock::time_point now);
  std::uint32_t CheckWrite(const canopen::ObjectEntry& e, std::int64_t v) const;
  void OnWritten(const canopen::ObjectEntry& e);

  mutable std::mutex mutex_;
  can::CanTransport& bus_;
  DrivePhysics& physics_;
  EmulatedNodeLink link_;
  EmulatedSdoServer sdo_;
  EmulatedEmcy emcy_;
  EmulatedHeartbeats heartbeats_;
  EmulatedPdos pdos_;
  EmulatedCia402 cia402_;
  EmulatedNmt nmt_;
  Clock::time_point now_{};  // time of the event being handled (for the dictionary's hooks)
  std::optional<std::pair<std::uint16_t, Clock::time_point>> injected_fault_;
};

}  // namespace forcesync::emulation::devices
