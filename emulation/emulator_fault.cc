#include "emulation/emulator_fault.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace forcesync::emulation {
namespace {

constexpr const char* kKinds =
    "heartbeat-stop, emcy, sdo-silence, sdo-abort, rdt-drop, rdt-reorder, sensor-stall, "
    "sensor-saturate, can-latency, rdt-latency";

struct Refusal {
  std::string text;
  [[noreturn]] void operator()(const std::string& why) const {
    throw std::invalid_argument("--fault '" + text + "': " + why);
  }
};

std::vector<std::string_view> Split(std::string_view s, char separator) {
  std::vector<std::string_view> parts;
  for (;;) {
    const std::size_t at = s.find(separator);
    parts.push_back(s.substr(0, at));
    if (at == std::string_view::npos) return parts;
    s.remove_prefix(at + 1);
  }
}

bool ParseDecimal(std::string_view s, double* v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*v);
}

bool ParseHex(std::string_view s, std::uint64_t max, std::uint64_t* v) {
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) s.remove_prefix(2);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v, 16);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && *v <= max;
}

double Seconds(const Refusal& refuse, std::string_view s, const char* what) {
  double v = 0;
  if (!ParseDecimal(s, &v) || v < 0)
    refuse(std::string(what) + " '" + std::string(s) + "' is not a number of seconds >= 0");
  return v;
}

double Duration(const Refusal& refuse, std::string_view s) {
  double v = 0;
  if (!ParseDecimal(s, &v) || !(v > 0))
    refuse("DURATION '" + std::string(s) + "' is not a number of seconds > 0");
  return v;
}

}  // namespace

std::string_view EmulatorFaultKindName(EmulatorFaultKind kind) {
  switch (kind) {
    case EmulatorFaultKind::kHeartbeatStop:
      return "heartbeat-stop";
    case EmulatorFaultKind::kEmcy:
      return "emcy";
    case EmulatorFaultKind::kSdoSilence:
      return "sdo-silence";
    case EmulatorFaultKind::kSdoAbort:
      return "sdo-abort";
    case EmulatorFaultKind::kRdtDrop:
      return "rdt-drop";
    case EmulatorFaultKind::kRdtReorder:
      return "rdt-reorder";
    case EmulatorFaultKind::kSensorStall:
      return "sensor-stall";
    case EmulatorFaultKind::kSensorSaturate:
      return "sensor-saturate";
    case EmulatorFaultKind::kCanLatency:
      return "can-latency";
    case EmulatorFaultKind::kRdtLatency:
      return "rdt-latency";
  }
  return "?";
}

bool IsDriveFault(EmulatorFaultKind kind) {
  switch (kind) {
    case EmulatorFaultKind::kHeartbeatStop:
    case EmulatorFaultKind::kEmcy:
    case EmulatorFaultKind::kSdoSilence:
    case EmulatorFaultKind::kSdoAbort:
    case EmulatorFaultKind::kCanLatency:
      return true;
    default:
      return false;
  }
}

EmulatorFault ParseEmulatorFault(std::string_view text) {
  const Refusal refuse{std::string(text)};
  EmulatorFault f;
  f.text = std::string(text);
  const std::size_t at = text.find('@');
  if (at == std::string_view::npos)
    refuse("expected KIND@T[:ARGS] (e.g. heartbeat-stop@enable+2, rdt-drop@0:0.1)");
  const std::string_view name = text.substr(0, at);
  bool known = false;
  for (int k = 0; k <= static_cast<int>(EmulatorFaultKind::kRdtLatency); ++k)
    if (EmulatorFaultKindName(static_cast<EmulatorFaultKind>(k)) == name) {
      f.kind = static_cast<EmulatorFaultKind>(k);
      known = true;
    }
  if (!known) refuse("unknown fault '" + std::string(name) + "'; known: " + kKinds);

  std::vector<std::string_view> parts = Split(text.substr(at + 1), ':');
  constexpr std::string_view kNode = "node=";
  if (parts.size() > 1 && parts.back().substr(0, kNode.size()) == kNode) {
    const std::string_view n = parts.back().substr(kNode.size());
    if (!IsDriveFault(f.kind))
      refuse(
          "node= is for the EPOS2's faults (heartbeat-stop, emcy, sdo-silence, sdo-abort, "
          "can-latency); " +
          std::string(name) + " is the Net F/T box's");
    unsigned id = 0;
    const auto r = std::from_chars(n.data(), n.data() + n.size(), id);
    if (n.empty() || r.ec != std::errc() || r.ptr != n.data() + n.size() || id < 1 || id > 127)
      refuse("node '" + std::string(n) + "' is not a CANopen node id 1..127 (decimal)");
    f.node = static_cast<std::uint8_t>(id);
    parts.pop_back();
  }
  std::string_view when = parts[0];
  constexpr std::string_view kEnable = "enable+";
  if (when.substr(0, kEnable.size()) == kEnable) {
    f.base = FaultTimeBase::kEnable;
    when.remove_prefix(kEnable.size());
  }
  f.at_s = Seconds(refuse, when, "T");
  const std::vector<std::string_view> args(parts.begin() + 1, parts.end());

  auto at_most = [&](std::size_t n, const char* form) {
    if (args.size() > n) refuse("too many arguments; " + std::string(name) + " takes " + form);
  };
  auto optional_duration = [&](std::size_t i) {
    if (args.size() > i) f.duration_s = Duration(refuse, args[i]);
  };
  auto fraction = [&](const char* form) {
    if (args.empty()) refuse("missing FRACTION; " + std::string(name) + " takes " + form);
    if (!ParseDecimal(args[0], &f.fraction) || !(f.fraction > 0 && f.fraction <= 1))
      refuse("FRACTION '" + std::string(args[0]) + "' is not a number in (0, 1]");
  };
  auto latency = [&](double max_ms, const char* form) {
    if (args.empty()) refuse("missing MS; " + std::string(name) + " takes " + form);
    if (!ParseDecimal(args[0], &f.latency_ms) || !(f.latency_ms > 0 && f.latency_ms <= max_ms))
      refuse("MS '" + std::string(args[0]) + "' is not a latency in (0, " +
             std::to_string(static_cast<int>(max_ms)) + "] ms");
  };

  switch (f.kind) {
    case EmulatorFaultKind::kHeartbeatStop:
    case EmulatorFaultKind::kSdoSilence:
    case EmulatorFaultKind::kSensorStall:
    case EmulatorFaultKind::kSensorSaturate:
      at_most(1, "T[:DURATION]");
      optional_duration(0);
      break;
    case EmulatorFaultKind::kEmcy: {
      at_most(1, "T[:CODE]");
      if (!args.empty()) {
        std::uint64_t code = 0;
        if (!ParseHex(args[0], 0xFFFF, &code) || code == 0)
          refuse("CODE '" + std::string(args[0]) +
                 "' is not an EMCY error code 0x0001..0xFFFF (hexadecimal; 0x0000 is \"error "
                 "reset\", not a fault)");
        f.error_code = static_cast<std::uint16_t>(code);
      }
      break;
    }
    case EmulatorFaultKind::kSdoAbort: {
      at_most(2, "T:INDEX[.SUB][:CODE]");
      if (args.empty()) refuse("missing INDEX; sdo-abort takes T:INDEX[.SUB][:CODE]");
      const std::vector<std::string_view> object = Split(args[0], '.');
      std::uint64_t index = 0, sub = 0;
      if (object.size() > 2 || !ParseHex(object[0], 0xFFFF, &index))
        refuse("INDEX '" + std::string(args[0]) +
               "' is not an object index 0x0000..0xFFFF (hexadecimal) with an optional .SUB");
      if (object.size() == 2) {
        if (!ParseHex(object[1], 0xFF, &sub))
          refuse("SUB '" + std::string(object[1]) +
                 "' is not a sub-index 0x00..0xFF (hexadecimal)");
        f.any_subindex = false;
      }
      f.object = {static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub)};
      if (args.size() > 1) {
        std::uint64_t code = 0;
        if (!ParseHex(args[1], 0xFFFFFFFF, &code) || code == 0)
          refuse("CODE '" + std::string(args[1]) +
                 "' is not an SDO abort code 0x00000001..0xFFFFFFFF (hexadecimal)");
        f.abort_code = static_cast<std::uint32_t>(code);
      }
      break;
    }
    case EmulatorFaultKind::kRdtDrop:
    case EmulatorFaultKind::kRdtReorder:
      at_most(2, "T:FRACTION[:DURATION]");
      fraction("T:FRACTION[:DURATION]");
      optional_duration(1);
      break;
    case EmulatorFaultKind::kCanLatency:
      at_most(2, "T:MS[:DURATION]");
      latency(10000, "T:MS[:DURATION]");
      optional_duration(1);
      break;
    case EmulatorFaultKind::kRdtLatency:
      at_most(2, "T:MS[:DURATION]");
      latency(1000, "T:MS[:DURATION]");
      optional_duration(1);
      break;
  }
  return f;
}

}  // namespace forcesync::emulation
