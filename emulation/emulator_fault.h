#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "hardware/canopen/object_address.h"

namespace forcesync::emulation {

/// What a fault of the rig emulator does (docs/rig_emulator.md, "Faults").
enum class EmulatorFaultKind {
  kHeartbeatStop,   ///< the drive's heartbeat (0x1017) stops
  kEmcy,            ///< EMCY with an error code, then the 402 fault (fault reaction, power off)
  kSdoSilence,      ///< SDO requests get no answer (the master's SDO times out)
  kSdoAbort,        ///< SDO requests for one object are aborted with a chosen code
  kRdtDrop,         ///< a fraction of the RDT records is lost
  kRdtReorder,      ///< a fraction of the RDT records is sent after the next one
  kSensorStall,     ///< the Net F/T box sends no records
  kSensorSaturate,  ///< every record flagged saturated (status 0x80020000), wrench clamped
  kCanLatency,      ///< SDO responses and TPDOs leave later
  kRdtLatency,      ///< RDT records leave later
};

/// "heartbeat-stop", "emcy", "sdo-silence", "sdo-abort", "rdt-drop", "rdt-reorder",
/// "sensor-stall", "sensor-saturate", "can-latency", "rdt-latency".
std::string_view EmulatorFaultKindName(EmulatorFaultKind kind);

/// The instant a fault's time counts from.
enum class FaultTimeBase {
  kReady,   ///< the emulator's time origin (when it printed "ready")
  kEnable,  ///< the drive's first transition to Operation enabled
};

/// One `--fault KIND@T[:ARGS]` of `forcesync emulate`, parsed:
///
///   T = SECONDS (after the emulator is ready) | enable+SECONDS (after the drive is first
///       enabled); SECONDS ≥ 0, decimal. ARGS by kind (CANopen numbers hexadecimal, "0x"
///       optional; DURATION [s] > 0: the fault is cleared again after it, else it stays):
///
///   heartbeat-stop@T[:DURATION]            sensor-stall@T[:DURATION]
///   emcy@T[:CODE]          CODE 0x0001..0xFFFF, default 0x1000 (EPOS2 "Generic Error")
///   sdo-silence@T[:DURATION]               sensor-saturate@T[:DURATION]
///   sdo-abort@T:INDEX[.SUB][:CODE]         every SDO request for 0xINDEX (or INDEX.SUB only)
///                          aborted with CODE (32 bit, default 0x08000020 "data cannot be
///                          transferred or stored to the application")
///   rdt-drop@T:FRACTION[:DURATION]         rdt-reorder@T:FRACTION[:DURATION]   FRACTION (0, 1]
///   can-latency@T:MS[:DURATION]            MS in (0, 10000] (SDO responses and TPDOs)
///   rdt-latency@T:MS[:DURATION]            MS in (0, 1000] (the box's largest queue)
///
/// The EPOS2's faults (heartbeat-stop, emcy, sdo-silence, sdo-abort, can-latency) take an optional
/// last argument node=N (N 1..127, decimal): only that node of the bus gets it; without it every
/// node does (the wrist has one). The Net F/T box's faults take none. Whether N is a node of the
/// emulated bus is the emulator's check (RigEmulator: a usage error naming the bus's node ids).
struct EmulatorFault {
  EmulatorFaultKind kind = EmulatorFaultKind::kHeartbeatStop;
  FaultTimeBase base = FaultTimeBase::kReady;
  double at_s = 0.0;                          ///< after the base [s]
  std::optional<double> duration_s;           ///< cleared after this [s]; none: stays
  std::uint16_t error_code = 0x1000;          ///< kEmcy
  hardware::canopen::ObjectAddress object{};  ///< kSdoAbort
  bool any_subindex = true;                   ///< kSdoAbort: INDEX without .SUB
  std::uint32_t abort_code = 0x08000020;      ///< kSdoAbort
  double fraction = 0.0;                      ///< kRdtDrop, kRdtReorder
  double latency_ms = 0.0;                    ///< kCanLatency, kRdtLatency
  std::optional<std::uint8_t> node;           ///< node=N: that node only; none: every node
  std::string text;                           ///< as given, for the log
};

/// True for the faults of an EPOS2 node (those that take node=N).
bool IsDriveFault(EmulatorFaultKind kind);

/// Parses one fault. Throws std::invalid_argument naming the text, what is wrong and what is
/// allowed (the kinds, the time forms, each argument's range).
EmulatorFault ParseEmulatorFault(std::string_view text);

}  // namespace forcesync::emulation
