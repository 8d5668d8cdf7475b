#include "emulation/devices/epos2_node_emulator.h"

#include <poll.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "hardware/canopen/cob_id.h"
#include "hardware/canopen/emcy.h"
#include "hardware/canopen/pdo_mapping.h"
#include "hardware/canopen/sdo_abort_code.h"
#include "hardware/canopen/sdo_protocol.h"
#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/epos2/epos2_objects.h"

namespace forcesync::emulation::devices {

using epos2::Cia402Command;
using epos2::Cia402CommandName;
using epos2::Cia402State;
using epos2::Cia402StateName;
using epos2::DecodeControlword;
using epos2::Epos2ErrorCodeText;
using epos2::Epos2Mode;
using epos2::Epos2ModeName;
using epos2::Epos2StatuswordOf;
using epos2::kEpos2DeviceType;
using epos2::kMaxonVendorId;
namespace controlword = epos2::controlword;
namespace statusword = epos2::statusword;
namespace object = epos2::object;
namespace epos2_error = epos2::epos2_error;

using canopen::Access;
using canopen::DataType;
using canopen::NmtCommand;
using canopen::NmtState;
using canopen::ObjectAddress;
using canopen::ObjectEntry;
namespace abort_code = canopen::sdo_abort;
namespace cob = canopen::cob_id;

struct Epos2NodeEmulator::Pdo {
  bool transmit = false;
  int number = 1;
  ObjectEntry* cob_id = nullptr;
  ObjectEntry* type = nullptr;
  ObjectEntry* inhibit = nullptr;  // TPDO only
  ObjectEntry* count = nullptr;
  std::array<ObjectEntry*, 8> entry{};
  // The mapping in force (resolved when it is written).
  std::array<ObjectEntry*, 8> mapped{};
  std::array<int, 8> size{};
  int mapped_count = 0;
  int bytes = 0;
  // Synchronous RPDO received, applied at the next SYNC; TPDO sync counter and last frame.
  bool pending = false;
  can::CanFrame pending_frame{};
  int sync_counter = 0;
  bool sent_once = false;
  can::CanFrame last_sent{};
  Clock::time_point last_sent_time{};

  bool valid() const { return !(cob_id->value & cob::kPdoInvalid); }
  std::uint32_t id() const { return static_cast<std::uint32_t>(cob_id->value) & 0x7FF; }
};

namespace {
constexpr double kStepSeconds =
    0.001;  // physics sub-step: the EPOS2's 1 kHz position/velocity loop

std::uint8_t ErrorRegisterFor(std::uint16_t code) {
  std::uint8_t r = canopen::error_register::kGeneric;
  switch (code >> 12) {
    case 0x2:
      r |= canopen::error_register::kCurrent;
      break;
    case 0x3:
      r |= canopen::error_register::kVoltage;
      break;
    case 0x4:
      r |= canopen::error_register::kTemperature;
      break;
    case 0x8:
      if ((code >> 8) == 0x81 || (code >> 8) == 0x82)
        r |= canopen::error_register::kCommunication;
      else
        r |= canopen::error_register::kDeviceProfile;
      break;
    default:
      r |= canopen::error_register::kManufacturer;
  }
  return r;
}

std::int64_t Clamp(std::int64_t v, DataType t) {
  return std::clamp(v, canopen::DataTypeMin(t), canopen::DataTypeMax(t));
}
}  // namespace

Epos2NodeEmulator::Epos2NodeEmulator(can::CanTransport& bus, const Epos2EmulatorConfig& config,
                                     DrivePhysics& physics, Log log)
    : bus_(bus),
      config_(config),
      units_(config.units),
      physics_(physics),
      log_(std::move(log)),
      sdo_(od_, config.node_id) {
  if (!canopen::IsValidNodeId(config.node_id))
    throw std::invalid_argument("Epos2NodeEmulator: node id " + std::to_string(config.node_id) +
                                " is not allowed; it must be in 1 .. 127");
  sdo_silent_ = config.sdo_silent;
  BuildDictionary();
  od_.set_write_hook([this](const ObjectEntry& e, std::int64_t v) { return CheckWrite(e, v); });
  od_.set_written_hook([this](const ObjectEntry& e) { OnWritten(e); });
}

Epos2NodeEmulator::~Epos2NodeEmulator() = default;

void Epos2NodeEmulator::BuildDictionary() {
  const std::uint8_t id = config_.node_id;
  using DT = DataType;
  od_.Add(object::kDeviceType, "Device Type", DT::kUnsigned32, Access::kConst, kEpos2DeviceType);
  od_.Add(object::kErrorRegister, "Error Register", DT::kUnsigned8, Access::kReadOnly, 0);
  od_.Add(object::kErrorHistoryCount, "Error History: Number of Errors", DT::kUnsigned8,
          Access::kReadWrite, 0, false, 0, 5);
  for (std::uint8_t s = 1; s <= 5; ++s)
    od_.Add({0x1003, s}, "Error History", DT::kUnsigned32, Access::kReadOnly, 0);
  od_.Add(object::kCobIdSync, "COB-ID SYNC Message", DT::kUnsigned32, Access::kReadWrite, 0x80,
          false, 0x80, 0x7FF);
  od_.AddString(object::kDeviceName, "Manufacturer Device Name", config_.device_name);
  od_.Add(object::kCobIdEmcy, "COB-ID Emergency Object", DT::kUnsigned32, Access::kReadOnly,
          cob::kEmcyBase + id);
  od_.Add({0x1016, 0}, "Consumer Heartbeat Time: Number of Entries", DT::kUnsigned8, Access::kConst,
          1);
  od_.Add(object::kConsumerHeartbeatTime, "Consumer Heartbeat Time", DT::kUnsigned32,
          Access::kReadWrite, 0);
  od_.Add(object::kProducerHeartbeatTime, "Producer Heartbeat Time", DT::kUnsigned16,
          Access::kReadWrite, 0);
  od_.Add({0x1018, 0}, "Identity Object: Number of Entries", DT::kUnsigned8, Access::kConst, 4);
  od_.Add(object::kVendorId, "Vendor ID", DT::kUnsigned32, Access::kConst, kMaxonVendorId);
  od_.Add(object::kProductCode, "Product Code", DT::kUnsigned32, Access::kConst,
          config_.product_code);
  od_.Add({0x1018, 3}, "Revision Number", DT::kUnsigned32, Access::kConst, 0);
  od_.Add({0x1018, 4}, "Serial Number", DT::kUnsigned32, Access::kConst, config_.serial_number);

  // PDO parameters with EPOS2-like defaults: the asynchronous default TPDOs (statusword on change)
  // stay on the bus unless the master disables them.
  struct Default {
    std::uint32_t cob;
    std::uint8_t type;
    std::vector<std::uint32_t> map;
  };
  const Default rpdo_defaults[4] = {{cob::kRpdoBase[0] + id, 255, {0x60400010}},
                                    {cob::kRpdoBase[1] + id, 255, {0x60400010, 0x60600008}},
                                    {cob::kRpdoBase[2] + id, 255, {0x60400010, 0x607A0020}},
                                    {cob::kRpdoBase[3] + id, 255, {0x60400010, 0x206B0020}}};
  const Default tpdo_defaults[4] = {
      {cob::kTpdoBase[0] + id + cob::kPdoNoRtr, 255, {0x60410010}},
      {cob::kTpdoBase[1] + id + cob::kPdoNoRtr, 255, {0x60410010, 0x60610008}},
      {cob::kTpdoBase[2] + id + cob::kPdoNoRtr, 255, {0x60410010, 0x60640020}},
      {cob::kTpdoBase[3] + id + cob::kPdoNoRtr, 255, {0x60410010, 0x606C0020}}};
  for (int transmit = 0; transmit < 2; ++transmit) {
    for (int n = 1; n <= 4; ++n) {
      const auto dir =
          transmit ? canopen::PdoDirection::kTransmit : canopen::PdoDirection::kReceive;
      const std::uint16_t comm = canopen::PdoCommunicationIndex(dir, n);
      const std::uint16_t map = canopen::PdoMappingIndex(dir, n);
      const Default& d = transmit ? tpdo_defaults[n - 1] : rpdo_defaults[n - 1];
      const std::string name =
          std::string(transmit ? "Transmit" : "Receive") + " PDO " + std::to_string(n);
      od_.Add({comm, 0}, name + " Parameter: Number of Entries", DT::kUnsigned8, Access::kConst,
              transmit ? 3 : 2);
      od_.Add({comm, 1}, name + " Parameter: COB-ID", DT::kUnsigned32, Access::kReadWrite, d.cob);
      od_.Add({comm, 2}, name + " Parameter: Transmission Type", DT::kUnsigned8, Access::kReadWrite,
              d.type);
      if (transmit)
        od_.Add({comm, 3}, name + " Parameter: Inhibit Time", DT::kUnsigned16, Access::kReadWrite,
                0);
      od_.Add({map, 0}, name + " Mapping: Number of Mapped Objects", DT::kUnsigned8,
              Access::kReadWrite, static_cast<std::int64_t>(d.map.size()), false, 0, 8);
      for (std::uint8_t s = 1; s <= 8; ++s)
        od_.Add({map, s}, name + " Mapping: Object " + std::to_string(s), DT::kUnsigned32,
                Access::kReadWrite, s <= d.map.size() ? d.map[s - 1] : 0);
    }
  }

  od_.Add(object::kCurrentActualAveraged, "Current Actual Value Averaged", DT::kInteger16,
          Access::kReadOnly, 0, true);
  od_.Add(object::kVelocityActualAveraged, "Velocity Actual Value Averaged", DT::kInteger32,
          Access::kReadOnly, 0, true);
  od_.Add(object::kCurrentModeSetting, "Current Mode Setting Value", DT::kInteger16,
          Access::kReadWrite, 0, true);
  od_.Add(object::kPositionModeSetting, "Position Mode Setting Value", DT::kInteger32,
          Access::kReadWrite, 0, true);
  od_.Add(object::kVelocityModeSetting, "Velocity Mode Setting Value", DT::kInteger32,
          Access::kReadWrite, 0, true);
  od_.Add(object::kEncoderPulseNumber, "Pulse Number Incremental Encoder 1", DT::kUnsigned32,
          Access::kReadWrite, config_.units.encoder_lines_per_revolution, false, 16, 2500000);
  od_.Add(object::kControlword, "Controlword", DT::kUnsigned16, Access::kReadWrite, 0, true);
  od_.Add(object::kStatusword, "Statusword", DT::kUnsigned16, Access::kReadOnly, 0, true);
  od_.Add(object::kQuickStopOptionCode, "Quick Stop Option Code", DT::kInteger16,
          Access::kReadWrite, 2, false, 0, 2);
  od_.Add(object::kModesOfOperation, "Modes of Operation", DT::kInteger8, Access::kReadWrite,
          static_cast<std::int8_t>(Epos2Mode::kProfilePosition), true);
  od_.Add(object::kModesOfOperationDisplay, "Modes of Operation Display", DT::kInteger8,
          Access::kReadOnly, static_cast<std::int8_t>(Epos2Mode::kProfilePosition), true);
  od_.Add(object::kPositionDemand, "Position Demand Value", DT::kInteger32, Access::kReadOnly, 0,
          true);
  od_.Add(object::kPositionActual, "Position Actual Value", DT::kInteger32, Access::kReadOnly, 0,
          true);
  od_.Add(object::kMaxFollowingError, "Max Following Error", DT::kUnsigned32, Access::kReadWrite,
          2000);
  od_.Add(object::kVelocityDemand, "Velocity Demand Value", DT::kInteger32, Access::kReadOnly, 0,
          true);
  od_.Add(object::kVelocityActual, "Velocity Actual Value", DT::kInteger32, Access::kReadOnly, 0,
          true);
  od_.Add(object::kCurrentActual, "Current Actual Value", DT::kInteger16, Access::kReadOnly, 0,
          true);
  od_.Add(object::kTargetPosition, "Target Position", DT::kInteger32, Access::kReadWrite, 0, true);
  od_.Add(object::kMaxProfileVelocity, "Max Profile Velocity", DT::kUnsigned32, Access::kReadWrite,
          25000, false, 1, 25000);
  od_.Add(object::kProfileVelocity, "Profile Velocity", DT::kUnsigned32, Access::kReadWrite, 1000,
          true, 1, 25000);
  od_.Add(object::kProfileAcceleration, "Profile Acceleration", DT::kUnsigned32, Access::kReadWrite,
          10000, true, 1, 0xFFFFFFFFLL);
  od_.Add(object::kProfileDeceleration, "Profile Deceleration", DT::kUnsigned32, Access::kReadWrite,
          10000, true, 1, 0xFFFFFFFFLL);
  od_.Add(object::kQuickStopDeceleration, "Quick Stop Deceleration", DT::kUnsigned32,
          Access::kReadWrite, 10000, false, 1, 0xFFFFFFFFLL);
  od_.Add(object::kMotionProfileType, "Motion Profile Type", DT::kInteger16, Access::kReadWrite, 0,
          false, 0, 1);
  od_.Add({0x6410, 0}, "Motor Data: Number of Entries", DT::kUnsigned8, Access::kConst, 5);
  od_.Add(object::kContinuousCurrentLimit, "Continuous Current Limit", DT::kUnsigned16,
          Access::kReadWrite, 5000, false, 1, 10000);  // EPOS2 70/10: 10 A continuous
  od_.Add(object::kOutputCurrentLimit, "Output Current Limit", DT::kUnsigned16, Access::kReadWrite,
          10000, false, 1, 25000);  // ≤ 2 × continuous (checked), 25 A peak
  od_.Add(object::kPolePairNumber, "Pole Pair Number", DT::kUnsigned8, Access::kReadWrite, 1, false,
          1, 255);
  od_.Add(object::kMaxSpeedInCurrentMode, "Max Speed in Current Mode", DT::kUnsigned32,
          Access::kReadWrite, 25000, false, 1, 100000);
  od_.Add(object::kThermalTimeConstantWinding, "Thermal Time Constant Winding", DT::kUnsigned16,
          Access::kReadWrite, 40, false, 1, 10000);

  for (int transmit = 0; transmit < 2; ++transmit) {
    for (int n = 1; n <= 4; ++n) {
      const auto dir =
          transmit ? canopen::PdoDirection::kTransmit : canopen::PdoDirection::kReceive;
      const std::uint16_t comm = canopen::PdoCommunicationIndex(dir, n);
      const std::uint16_t map = canopen::PdoMappingIndex(dir, n);
      Pdo p;
      p.transmit = transmit;
      p.number = n;
      p.cob_id = od_.Find({comm, 1});
      p.type = od_.Find({comm, 2});
      p.inhibit = transmit ? od_.Find({comm, 3}) : nullptr;
      p.count = od_.Find({map, 0});
      for (std::uint8_t s = 1; s <= 8; ++s) p.entry[s - 1] = od_.Find({map, s});
      (transmit ? tpdos_ : rpdos_).push_back(p);
    }
  }
  ResolvePdos();
}

// ------------------------------------------------------------------------------ logging, sending

void Epos2NodeEmulator::LogEvent(Clock::time_point t, std::string_view kind, ObjectAddress a,
                                 std::int64_t value, std::uint32_t code, std::string detail) {
  if (!log_) return;
  Epos2EmulatorEvent e;
  e.time = t;
  e.kind = kind;
  e.node = config_.node_id;
  e.address = a;
  e.value = value;
  e.code = code;
  e.detail = std::move(detail);
  log_(e);
}

void Epos2NodeEmulator::Send(const can::CanFrame& f, bool response, Clock::time_point now) {
  if (response && latency_.count() > 0) {
    delayed_.emplace_back(now + latency_, f);
    return;
  }
  bus_.Send(f);
}

void Epos2NodeEmulator::SendEmcy(std::uint16_t code, std::uint8_t reg, Clock::time_point now) {
  canopen::EmcyMessage m;
  m.node = config_.node_id;
  m.error_code = code;
  m.error_register = reg;
  bus_.Send(canopen::EncodeEmcy(m));
  ++emcys_sent_;
  LogEvent(now, "emcy", {}, 0, code, canopen::Describe(m, &Epos2ErrorCodeText));
}

// ------------------------------------------------------------------------------ PDO mapping rules

void Epos2NodeEmulator::ResolvePdos() {
  for (auto* list : {&rpdos_, &tpdos_}) {
    for (Pdo& p : *list) {
      p.mapped_count = 0;
      p.bytes = 0;
      p.pending = false;
      p.sent_once = false;
      p.sync_counter = 0;
      const int n = static_cast<int>(p.count->value);
      for (int i = 0; i < n; ++i) {
        const auto e =
            canopen::DecodePdoMappingEntry(static_cast<std::uint32_t>(p.entry[i]->value));
        ObjectEntry* o = od_.Find(e.address);
        if (!o) {  // only possible for a corrupt default; the write hook refuses such mappings
          p.mapped_count = 0;
          p.bytes = 0;
          break;
        }
        p.mapped[static_cast<std::size_t>(i)] = o;
        p.size[static_cast<std::size_t>(i)] = e.bits / 8;
        p.bytes += e.bits / 8;
        ++p.mapped_count;
      }
    }
  }
}

std::uint32_t Epos2NodeEmulator::CheckWrite(const ObjectEntry& e, std::int64_t v) {
  const std::uint16_t index = e.address.index;
  const std::uint8_t sub = e.address.subindex;
  if (index >= 0x1400 && index <= 0x1BFF) {
    // The EPOS2 refuses changes of its PDO parameters while operational.
    if (nmt_ == NmtState::kOperational) return abort_code::kEpos2WrongNmtState;
    const bool transmit = index >= 0x1800;
    const bool mapping = (index >= 0x1600 && index <= 0x17FF) || index >= 0x1A00;
    const int n = (index & 0x1FF) + 1;
    if (n > 4) return abort_code::kObjectDoesNotExist;
    Pdo& p = (transmit ? tpdos_ : rpdos_)[static_cast<std::size_t>(n - 1)];
    if (!mapping) {
      if (sub == 1) {
        if (v & cob::kPdoExtended) return abort_code::kInvalidValue;  // 11-bit ids only
        const bool now_valid = !(v & cob::kPdoInvalid);
        if (p.valid() && now_valid && (v & 0x7FF) != static_cast<std::int64_t>(p.id()))
          return abort_code::kInvalidValue;  // CiA 301: no new id while the PDO exists
      } else if (sub == 2) {
        if (!(v <= 240 || v == 254 || v == 255)) return abort_code::kInvalidValue;
      }
      return 0;
    }
    // Mapping: CiA 301 — only while the PDO does not exist.
    if (p.valid()) return abort_code::kUnsupportedAccess;
    auto check_entry = [&](std::uint32_t raw, int* bits) -> std::uint32_t {
      const auto m = canopen::DecodePdoMappingEntry(raw);
      const ObjectEntry* o = od_.Find(m.address);
      if (!o) return abort_code::kObjectDoesNotExist;
      if (!o->pdo_mappable) return abort_code::kObjectNotMappable;
      const bool readable = o->access != Access::kWriteOnly;
      const bool writable = o->access == Access::kReadWrite || o->access == Access::kWriteOnly;
      if (transmit ? !readable : !writable) return abort_code::kObjectNotMappable;
      if (m.bits != 8 * canopen::DataTypeSize(o->type))
        return abort_code::kGeneralParameterIncompatibility;
      *bits = m.bits;
      return 0;
    };
    if (sub == 0) {
      if (v > 8) return abort_code::kPdoLengthExceeded;
      int total = 0;
      for (int i = 0; i < v; ++i) {
        int bits = 0;
        if (const auto c = check_entry(
                static_cast<std::uint32_t>(p.entry[static_cast<std::size_t>(i)]->value), &bits))
          return c;
        total += bits;
      }
      if (total > 64) return abort_code::kPdoLengthExceeded;
      return 0;
    }
    if (p.count->value != 0) return abort_code::kUnsupportedAccess;
    if (v == 0) return 0;
    int bits = 0;
    return check_entry(static_cast<std::uint32_t>(v), &bits);
  }
  if (e.address == object::kModesOfOperation) {
    if (v != -3 && v != -2 && v != -1 && v != 1) return abort_code::kInvalidValue;
  } else if (e.address == object::kOutputCurrentLimit) {
    if (v > 2 * od_.Get(object::kContinuousCurrentLimit)) return abort_code::kValueTooHigh;
  } else if (e.address == object::kProfileVelocity) {
    if (v > od_.Get(object::kMaxProfileVelocity)) return abort_code::kValueTooHigh;
  } else if (e.address == object::kVelocityModeSetting) {
    const std::int64_t max = od_.Get(object::kMaxProfileVelocity);
    if (v > max) return abort_code::kValueTooHigh;
    if (v < -max) return abort_code::kValueTooLow;
  } else if (e.address == object::kErrorHistoryCount) {
    if (v != 0) return abort_code::kInvalidValue;  // only 0 (clear) may be written
  }
  return 0;
}

void Epos2NodeEmulator::OnWritten(const ObjectEntry& e) {
  const std::uint16_t index = e.address.index;
  if (index >= 0x1400 && index <= 0x1BFF) {
    ResolvePdos();
  } else if (e.address == object::kControlword) {
    OnControlword(static_cast<std::uint16_t>(e.value), now_);
  } else if (e.address == object::kModesOfOperation) {
    od_.Set(object::kModesOfOperationDisplay, e.value);
    profile_moving_ = false;
    profile_position_ = physics_.Measure().position_rad;
    LogEvent(now_, "mode", e.address, e.value, 0,
             std::string(Epos2ModeName(static_cast<Epos2Mode>(e.value))));
    UpdateDemand();
  } else if (e.address == object::kConsumerHeartbeatTime) {
    ConfigureHeartbeatConsumer();
  } else if (e.address == object::kProducerHeartbeatTime) {
    next_heartbeat_ = now_;
  } else if (e.address == object::kErrorHistoryCount) {
    for (std::uint8_t s = 1; s <= 5; ++s) od_.Set({0x1003, s}, 0);
  } else if (e.address == object::kPositionModeSetting ||
             e.address == object::kVelocityModeSetting ||
             e.address == object::kCurrentModeSetting) {
    UpdateDemand();
  }
}

void Epos2NodeEmulator::ConfigureHeartbeatConsumer() {
  const std::int64_t v = od_.Get(object::kConsumerHeartbeatTime);
  consumer_node_ = static_cast<std::uint8_t>((v >> 16) & 0xFF);
  const auto ms = std::chrono::milliseconds(v & 0xFFFF);
  if (consumer_node_ >= 1 && consumer_node_ <= 127 && ms.count() > 0)
    consumer_.emplace(ms);
  else
    consumer_.reset();
  master_heartbeat_lost_ = false;
}

// ------------------------------------------------------------------------------ 402 and physics

std::uint16_t Epos2NodeEmulator::Statusword() const {
  std::uint16_t sw = Epos2StatuswordOf(state_);
  const auto mode = static_cast<Epos2Mode>(od_.Get(object::kModesOfOperationDisplay));
  if (state_ == Cia402State::kOperationEnabled && mode == Epos2Mode::kProfilePosition &&
      !profile_moving_)
    sw |= statusword::kTargetReached;
  if (setpoint_acknowledged_) sw |= statusword::kSetPointAcknowledge;
  return sw;
}

void Epos2NodeEmulator::UpdateDemand() {
  const auto mode = static_cast<Epos2Mode>(od_.Get(object::kModesOfOperationDisplay));
  switch (state_) {
    case Cia402State::kOperationEnabled:
      switch (mode) {
        case Epos2Mode::kPosition:
          demand_ = {DriveDemand::Kind::kPosition,
                     units_.CountsToPosition(od_.Get(object::kPositionModeSetting))};
          break;
        case Epos2Mode::kVelocity:
          demand_ = {DriveDemand::Kind::kVelocity,
                     units_.RpmToVelocity(od_.Get(object::kVelocityModeSetting))};
          break;
        case Epos2Mode::kCurrent: {
          const std::int64_t limit = od_.Get(object::kOutputCurrentLimit);
          demand_ = {DriveDemand::Kind::kCurrent,
                     units_.MilliampsToCurrent(
                         std::clamp(od_.Get(object::kCurrentModeSetting), -limit, limit))};
          break;
        }
        case Epos2Mode::kProfilePosition:
          demand_ = {DriveDemand::Kind::kPosition, profile_position_};
          break;
      }
      break;
    case Cia402State::kQuickStopActive:
    case Cia402State::kFaultReactionActive:
      demand_ = {DriveDemand::Kind::kVelocity, ramp_velocity_};
      break;
    default:
      demand_ = {DriveDemand::Kind::kPowerOff, 0};
  }
}

void Epos2NodeEmulator::SetState(Cia402State s, Clock::time_point now, const char* why) {
  if (s == state_) return;
  const DriveMeasurement m = physics_.Measure();
  if (s == Cia402State::kQuickStopActive || s == Cia402State::kFaultReactionActive)
    ramp_velocity_ = m.velocity_rad_s;
  if (s == Cia402State::kOperationEnabled) {
    profile_position_ = m.position_rad;
    profile_velocity_ = 0;
    profile_moving_ = false;
  }
  if (s != Cia402State::kOperationEnabled) setpoint_acknowledged_ = false;
  state_ = s;
  od_.Set(object::kStatusword, Statusword());
  LogEvent(now, "402-state", object::kStatusword, static_cast<std::int64_t>(s), 0,
           std::string(Cia402StateName(s)) + " (" + why + ")");
  UpdateDemand();
}

void Epos2NodeEmulator::EnterFault(std::uint16_t code, Clock::time_point now,
                                   const std::string& why) {
  ++faults_;
  last_error_code_ = code;
  const std::uint8_t reg = ErrorRegisterFor(code);
  od_.Set(object::kErrorRegister, reg);
  for (std::uint8_t s = 5; s > 1; --s)
    od_.Set({0x1003, s}, od_.Get({0x1003, static_cast<std::uint8_t>(s - 1)}));
  od_.Set({0x1003, 1}, code);
  od_.Set(object::kErrorHistoryCount,
          std::min<std::int64_t>(5, od_.Get(object::kErrorHistoryCount) + 1));
  LogEvent(
      now, "fault", {}, 0, code,
      std::string(Epos2ErrorCodeText(code).empty() ? "device error" : Epos2ErrorCodeText(code)) +
          ": " + why);
  SendEmcy(code, reg, now);
  if (state_ == Cia402State::kOperationEnabled || state_ == Cia402State::kQuickStopActive)
    SetState(Cia402State::kFaultReactionActive, now,
             "fault reaction: braking on the quick stop ramp");
  else if (state_ != Cia402State::kFaultReactionActive)
    SetState(Cia402State::kFault, now, "fault");
}

void Epos2NodeEmulator::OnControlword(std::uint16_t cw, Clock::time_point now) {
  const bool bit7_rising = (cw & 0x80) && !(controlword_ & 0x80);
  const bool bit4_rising =
      (cw & controlword::kNewSetPoint) && !(controlword_ & controlword::kNewSetPoint);
  const bool bit4_falling =
      !(cw & controlword::kNewSetPoint) && (controlword_ & controlword::kNewSetPoint);
  controlword_ = cw;
  if (state_ == Cia402State::kFault) {
    if (bit7_rising) {
      od_.Set(object::kErrorRegister, 0);
      master_heartbeat_lost_ = false;
      LogEvent(now, "fault-reset", object::kControlword, cw, last_error_code_,
               "rising edge of controlword bit 7");
      SendEmcy(0x0000, 0, now);
      SetState(Cia402State::kSwitchOnDisabled, now, "fault reset");
    }
    return;
  }
  if (state_ == Cia402State::kFaultReactionActive || state_ == Cia402State::kNotReadyToSwitchOn)
    return;
  const Cia402Command c = DecodeControlword(cw & 0x7F);
  const Cia402State s = state_;
  auto go = [&](Cia402State to) { SetState(to, now, std::string(Cia402CommandName(c)).c_str()); };
  switch (s) {
    case Cia402State::kSwitchOnDisabled:
      if (c == Cia402Command::kShutdown) go(Cia402State::kReadyToSwitchOn);
      break;
    case Cia402State::kReadyToSwitchOn:
      if (c == Cia402Command::kSwitchOn)
        go(Cia402State::kSwitchedOn);
      else if (c == Cia402Command::kEnableOperation)
        go(Cia402State::kOperationEnabled);
      else if (c == Cia402Command::kDisableVoltage || c == Cia402Command::kQuickStop)
        go(Cia402State::kSwitchOnDisabled);
      break;
    case Cia402State::kSwitchedOn:
      if (c == Cia402Command::kEnableOperation)
        go(Cia402State::kOperationEnabled);
      else if (c == Cia402Command::kShutdown)
        go(Cia402State::kReadyToSwitchOn);
      else if (c == Cia402Command::kDisableVoltage || c == Cia402Command::kQuickStop)
        go(Cia402State::kSwitchOnDisabled);
      break;
    case Cia402State::kOperationEnabled:
      if (c == Cia402Command::kSwitchOn)
        go(Cia402State::kSwitchedOn);  // disable operation
      else if (c == Cia402Command::kShutdown)
        go(Cia402State::kReadyToSwitchOn);
      else if (c == Cia402Command::kDisableVoltage)
        go(Cia402State::kSwitchOnDisabled);
      else if (c == Cia402Command::kQuickStop)
        go(Cia402State::kQuickStopActive);
      break;
    case Cia402State::kQuickStopActive:
      if (c == Cia402Command::kDisableVoltage) go(Cia402State::kSwitchOnDisabled);
      break;
    default:
      break;
  }
  if (state_ == Cia402State::kOperationEnabled &&
      static_cast<Epos2Mode>(od_.Get(object::kModesOfOperationDisplay)) ==
          Epos2Mode::kProfilePosition) {
    if (bit4_rising) {
      profile_target_ = units_.CountsToPosition(od_.Get(object::kTargetPosition));
      profile_moving_ = true;
      setpoint_acknowledged_ = true;
      LogEvent(now, "profile-target", object::kTargetPosition, od_.Get(object::kTargetPosition), 0,
               "new set-point accepted");
    } else if (bit4_falling) {
      setpoint_acknowledged_ = false;
    }
  }
  od_.Set(object::kStatusword, Statusword());
}

void Epos2NodeEmulator::Advance(Clock::time_point now) {
  if (!powered_) return;
  double remaining = std::chrono::duration<double>(now - last_advance_).count();
  if (remaining <= 0) return;
  last_advance_ = now;
  const double qs_decel = units_.RpmToVelocity(od_.Get(object::kQuickStopDeceleration)) *
                          (config_.units.invert_direction ? -1 : 1);
  while (remaining > 1e-12) {
    const double h = std::min(remaining, kStepSeconds);
    remaining -= h;
    if (state_ == Cia402State::kQuickStopActive || state_ == Cia402State::kFaultReactionActive) {
      const double dv = std::abs(qs_decel) * h;
      ramp_velocity_ =
          std::abs(ramp_velocity_) <= dv ? 0 : ramp_velocity_ - std::copysign(dv, ramp_velocity_);
      demand_ = {DriveDemand::Kind::kVelocity, ramp_velocity_};
      if (ramp_velocity_ == 0) {
        physics_.Step(demand_, h);
        if (state_ == Cia402State::kQuickStopActive)
          SetState(Cia402State::kSwitchOnDisabled, now, "quick stop completed");
        else
          SetState(Cia402State::kFault, now, "fault reaction completed");
        continue;
      }
    } else if (state_ == Cia402State::kOperationEnabled && profile_moving_ &&
               static_cast<Epos2Mode>(od_.Get(object::kModesOfOperationDisplay)) ==
                   Epos2Mode::kProfilePosition) {
      const double sign = config_.units.invert_direction ? -1 : 1;
      const double vmax = std::abs(units_.RpmToVelocity(od_.Get(object::kProfileVelocity)) * sign);
      const double acc = std::abs(units_.RpmToVelocity(od_.Get(object::kProfileAcceleration)));
      const double dec = std::abs(units_.RpmToVelocity(od_.Get(object::kProfileDeceleration)));
      const double to_go = profile_target_ - profile_position_;
      const double dir = to_go >= 0 ? 1.0 : -1.0;
      const double v = profile_velocity_;
      const double braking = v * v / (2 * dec);
      double nv;
      if (std::abs(to_go) <= braking + std::abs(v) * h && v * dir > 0)
        nv = v - std::copysign(std::min(std::abs(v), dec * h), v);
      else
        nv = std::clamp(v + dir * acc * h, -vmax, vmax);
      profile_position_ += 0.5 * (v + nv) * h;
      profile_velocity_ = nv;
      if (std::abs(profile_target_ - profile_position_) < 0.5 / units_.counts_per_radian() ||
          (nv == 0 && std::abs(profile_target_ - profile_position_) < dec * h * h)) {
        profile_position_ = profile_target_;
        profile_velocity_ = 0;
        profile_moving_ = false;
      }
      demand_ = {DriveDemand::Kind::kPosition, profile_position_};
    }
    physics_.Step(demand_, h);
    const DriveMeasurement m = physics_.Measure();
    const double av = 1 - std::exp(-2 * 3.14159265358979 * 5.0 * h);   // 0x2028: 5 Hz low-pass
    const double ai = 1 - std::exp(-2 * 3.14159265358979 * 50.0 * h);  // 0x2027: 50 Hz low-pass
    averaged_velocity_ += av * (m.velocity_rad_s - averaged_velocity_);
    averaged_current_ += ai * (m.current_a - averaged_current_);
    if (state_ == Cia402State::kOperationEnabled && demand_.kind == DriveDemand::Kind::kPosition) {
      const std::int64_t err = std::llabs(units_.PositionToCounts(demand_.value) -
                                          units_.PositionToCounts(m.position_rad));
      if (err > od_.Get(object::kMaxFollowingError)) {
        char why[96];
        std::snprintf(why, sizeof why, "following error %lld qc exceeds 0x6065 = %lld qc",
                      static_cast<long long>(err),
                      static_cast<long long>(od_.Get(object::kMaxFollowingError)));
        EnterFault(epos2_error::kFollowingError, now, why);
      }
    }
  }
  UpdateActuals();
}

void Epos2NodeEmulator::UpdateActuals() {
  const DriveMeasurement m = physics_.Measure();
  od_.Set(object::kPositionActual,
          Clamp(units_.PositionToCounts(m.position_rad), DataType::kInteger32));
  od_.Set(object::kVelocityActual,
          Clamp(units_.VelocityToRpm(m.velocity_rad_s), DataType::kInteger32));
  od_.Set(object::kCurrentActual,
          Clamp(units_.CurrentToMilliamps(m.current_a), DataType::kInteger16));
  od_.Set(object::kVelocityActualAveraged,
          Clamp(units_.VelocityToRpm(averaged_velocity_), DataType::kInteger32));
  od_.Set(object::kCurrentActualAveraged,
          Clamp(units_.CurrentToMilliamps(averaged_current_), DataType::kInteger16));
  if (demand_.kind == DriveDemand::Kind::kPosition)
    od_.Set(object::kPositionDemand,
            Clamp(units_.PositionToCounts(demand_.value), DataType::kInteger32));
  if (demand_.kind == DriveDemand::Kind::kVelocity)
    od_.Set(object::kVelocityDemand,
            Clamp(units_.VelocityToRpm(demand_.value), DataType::kInteger32));
  od_.Set(object::kStatusword, Statusword());
}

// ------------------------------------------------------------------------------ frames

void Epos2NodeEmulator::PowerOnLocked(Clock::time_point now) {
  powered_ = true;
  last_advance_ = now;
  nmt_ = NmtState::kPreOperational;
  bus_.Send(canopen::EncodeHeartbeat(config_.node_id, NmtState::kBootUp));
  LogEvent(now, "boot-up", {}, 0, 0, "initialisation done: boot-up message, pre-operational");
  next_heartbeat_ = now + std::chrono::milliseconds(od_.Get(object::kProducerHeartbeatTime));
  // Initialisation ends in "switch on disabled" (CiA 402 transitions 0 and 1); a reset of the
  // communication alone leaves the drive's state as it was.
  if (state_ == Cia402State::kNotReadyToSwitchOn)
    SetState(Cia402State::kSwitchOnDisabled, now, "power on");
  UpdateActuals();
}

void Epos2NodeEmulator::PowerOn(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  if (!powered_) PowerOnLocked(now);
}

void Epos2NodeEmulator::HandleNmt(NmtCommand c, Clock::time_point now) {
  LogEvent(now, "nmt", {}, static_cast<std::int64_t>(c), 0,
           std::string(canopen::NmtCommandName(c)));
  switch (c) {
    case NmtCommand::kStart:
      nmt_ = NmtState::kOperational;
      break;
    case NmtCommand::kStop:
      nmt_ = NmtState::kStopped;
      break;
    case NmtCommand::kEnterPreOperational:
      nmt_ = NmtState::kPreOperational;
      break;
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication: {
      if (c == NmtCommand::kResetNode) {
        od_.ResetToDefaults(0x0000, 0xFFFF);
        controlword_ = 0;
        state_ = Cia402State::kNotReadyToSwitchOn;
        profile_moving_ = false;
      } else {
        od_.ResetToDefaults(0x1000, 0x1FFF);
      }
      ResolvePdos();
      ConfigureHeartbeatConsumer();
      sdo_.Reset();
      delayed_.clear();
      powered_ = false;
      PowerOnLocked(now);
      break;
    }
  }
}

void Epos2NodeEmulator::HandleSdo(const can::CanFrame& f, Clock::time_point now) {
  ++sdo_requests_;
  const ObjectAddress a = canopen::sdo::GetMultiplexer(f);
  if (nmt_ == NmtState::kStopped || sdo_silent_) {
    ++sdo_ignored_;
    LogEvent(now, "sdo-ignored", a, 0, 0, sdo_silent_ ? "SDO silence knob" : "NMT stopped");
    return;
  }
  can::CanFrame response;
  if (!sdo_.HandleRequest(f, now, &response)) return;
  const std::uint8_t ccs = canopen::sdo::CommandSpecifier(f.data[0]);
  if (canopen::sdo::CommandSpecifier(response.data[0]) == canopen::sdo::kCsAbort) {
    const std::uint32_t code = canopen::sdo::AbortCodeOf(response);
    LogEvent(now, "sdo-abort", canopen::sdo::GetMultiplexer(response), 0, code,
             std::string(canopen::SdoAbortCodeText(code)));
  } else if (ccs == canopen::sdo::kCcsInitiateDownload) {
    const ObjectEntry* e = od_.Find(a);
    LogEvent(now, "sdo-download", a, e ? e->value : 0, 0, e ? e->name : std::string());
  } else if (ccs == canopen::sdo::kCcsInitiateUpload) {
    const ObjectEntry* e = od_.Find(a);
    LogEvent(now, "sdo-upload", a, e ? e->value : 0, 0, e ? e->name : std::string());
  }
  Send(response, true, now);
}

void Epos2NodeEmulator::ApplyRpdo(Pdo& p, const can::CanFrame& f, Clock::time_point now) {
  int offset = 0;
  for (int i = 0; i < p.mapped_count; ++i) {
    ObjectEntry* o = p.mapped[static_cast<std::size_t>(i)];
    const int n = p.size[static_cast<std::size_t>(i)];
    const std::int64_t v = canopen::LoadLittleEndian(&f.data[static_cast<std::size_t>(offset)], n,
                                                     canopen::DataTypeIsSigned(o->type));
    offset += n;
    if (const std::uint32_t code = od_.WriteFromPdo(*o, v))
      LogEvent(now, "rpdo-refused", o->address, v, code,
               std::string(canopen::SdoAbortCodeText(code)));
  }
}

void Epos2NodeEmulator::HandleRpdo(Pdo& p, const can::CanFrame& f, Clock::time_point now) {
  ++rpdos_received_;
  LogEvent(now, "rpdo", {static_cast<std::uint16_t>(f.id), 0}, p.number);
  if (f.dlc < p.bytes) {
    EnterFault(epos2_error::kCanPdoLength, now,
               "RPDO" + std::to_string(p.number) + " with " + std::to_string(f.dlc) +
                   " bytes, mapping needs " + std::to_string(p.bytes));
    return;
  }
  if (p.type->value <= 240) {
    p.pending = true;
    p.pending_frame = f;
  } else {
    ApplyRpdo(p, f, now);
  }
}

bool Epos2NodeEmulator::BuildTpdo(const Pdo& p, can::CanFrame* f) const {
  *f = canopen::MakeFrame(p.id(), static_cast<std::uint8_t>(p.bytes));
  int offset = 0;
  for (int i = 0; i < p.mapped_count; ++i) {
    const int n = p.size[static_cast<std::size_t>(i)];
    canopen::StoreLittleEndian(p.mapped[static_cast<std::size_t>(i)]->value, n,
                               &f->data[static_cast<std::size_t>(offset)]);
    offset += n;
  }
  return true;
}

void Epos2NodeEmulator::SendTpdo(Pdo& p, Clock::time_point now) {
  can::CanFrame f;
  BuildTpdo(p, &f);
  Send(f, true, now);
  p.last_sent = f;
  p.sent_once = true;
  p.last_sent_time = now;
  ++tpdos_sent_;
  LogEvent(now, "tpdo", {static_cast<std::uint16_t>(f.id), 0}, p.number);
}

void Epos2NodeEmulator::HandleSync(Clock::time_point now) {
  if (nmt_ != NmtState::kOperational) return;
  ++syncs_;
  LogEvent(now, "sync");
  for (Pdo& p : rpdos_)
    if (p.pending) {
      p.pending = false;
      ApplyRpdo(p, p.pending_frame, now);
    }
  UpdateActuals();
  for (Pdo& p : tpdos_) {
    if (!p.valid() || p.type->value > 240 || p.mapped_count == 0) continue;
    const int every = std::max<int>(1, static_cast<int>(p.type->value));
    if (++p.sync_counter >= every) {
      p.sync_counter = 0;
      SendTpdo(p, now);
    }
  }
}

void Epos2NodeEmulator::HandleFrame(const can::CanFrame& f, Clock::time_point now) {
  if (f.error || f.extended) return;
  const std::uint8_t id = config_.node_id;
  if (f.id == cob::kNmt) {
    if (auto m = canopen::DecodeNmtCommand(f))
      if (m->node == 0 || m->node == id) HandleNmt(m->command, now);
    return;
  }
  if (f.id == (static_cast<std::uint32_t>(od_.Get(object::kCobIdSync)) & 0x7FF) && !f.rtr) {
    HandleSync(now);
    return;
  }
  if (f.id == cob::kSdoClientToServer + id) {
    HandleSdo(f, now);
    return;
  }
  if (consumer_ && f.id == cob::kHeartbeatBase + consumer_node_) {
    if (auto hb = canopen::DecodeHeartbeat(f)) consumer_->OnHeartbeat(hb->state, now);
    return;
  }
  if (nmt_ != NmtState::kOperational || f.rtr) return;
  for (Pdo& p : rpdos_)
    if (p.valid() && p.mapped_count > 0 && p.id() == f.id) {
      HandleRpdo(p, f, now);
      return;
    }
}

void Epos2NodeEmulator::Poll(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  now_ = now;
  if (!powered_) PowerOnLocked(now);
  Advance(now);
  if (injected_fault_ && now >= injected_fault_->second) {
    const std::uint16_t code = injected_fault_->first;
    injected_fault_.reset();
    EnterFault(code, now, "injected by the fault knob");
  }
  can::CanFrame f;
  while (bus_.Receive(&f, std::chrono::microseconds(0))) HandleFrame(f, now);
  if (consumer_ && consumer_->Poll(now)) {
    master_heartbeat_lost_ = true;
    char why[96];
    std::snprintf(why, sizeof why, "no heartbeat of node %u for %lld ms (0x1016:01)",
                  unsigned{consumer_node_},
                  static_cast<long long>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                             consumer_->consumer_time())
                                             .count()));
    LogEvent(now, "master-heartbeat-lost", object::kConsumerHeartbeatTime, consumer_node_, 0, why);
    EnterFault(epos2_error::kCanLifeGuard, now, why);
  }
  if (heartbeat_stop_at_ && now >= *heartbeat_stop_at_) {
    heartbeat_stop_at_.reset();
    heartbeat_stopped_ = true;
    LogEvent(now, "heartbeat-stopped", object::kProducerHeartbeatTime, 0, 0,
             "fault knob: the node's heartbeat stops");
  }
  const std::int64_t period = od_.Get(object::kProducerHeartbeatTime);
  if (period > 0 && !heartbeat_stopped_ && now >= next_heartbeat_) {
    bus_.Send(canopen::EncodeHeartbeat(config_.node_id, nmt_));
    ++heartbeats_sent_;
    next_heartbeat_ += std::chrono::milliseconds(period);
    if (next_heartbeat_ <= now) next_heartbeat_ = now + std::chrono::milliseconds(period);
  }
  can::CanFrame abort;
  if (sdo_.Poll(now, &abort)) {
    LogEvent(now, "sdo-abort", canopen::sdo::GetMultiplexer(abort), 0, canopen::sdo_abort::kTimeout,
             "segmented transfer abandoned by the client");
    Send(abort, true, now);
  }
  if (nmt_ == NmtState::kOperational) {
    for (Pdo& p : tpdos_) {  // asynchronous TPDOs: on change, no faster than the inhibit time
      if (!p.valid() || p.type->value < 254 || p.mapped_count == 0) continue;
      can::CanFrame t;
      BuildTpdo(p, &t);
      const auto inhibit = std::chrono::microseconds(100 * p.inhibit->value);
      if ((!p.sent_once || !(t == p.last_sent)) &&
          (!p.sent_once || now - p.last_sent_time >= inhibit))
        SendTpdo(p, now);
    }
  }
  while (!delayed_.empty() && delayed_.front().first <= now) {
    bus_.Send(delayed_.front().second);
    delayed_.pop_front();
  }
  bus_.Flush();
}

Epos2NodeEmulator::Clock::time_point Epos2NodeEmulator::NextDeadline() const {
  std::lock_guard lock(mutex_);
  Clock::time_point t = Clock::time_point::max();
  if (!powered_) return Clock::now();
  const std::int64_t period = od_.Get(object::kProducerHeartbeatTime);
  if (period > 0 && !heartbeat_stopped_) t = std::min(t, next_heartbeat_);
  if (heartbeat_stop_at_) t = std::min(t, *heartbeat_stop_at_);
  if (consumer_) t = std::min(t, consumer_->deadline());
  t = std::min(t, sdo_.deadline());
  if (injected_fault_) t = std::min(t, injected_fault_->second);
  if (!delayed_.empty()) t = std::min(t, delayed_.front().first);
  if (demand_.kind != DriveDemand::Kind::kPowerOff)
    t = std::min(t, last_advance_ + std::chrono::milliseconds(1));
  return t;
}

void Epos2NodeEmulator::Run(std::stop_token stop) {
  while (!stop.stop_requested()) {
    const Clock::time_point now = Clock::now();
    Poll(now);
    const Clock::time_point until = std::min(NextDeadline(), now + std::chrono::milliseconds(10));
    const auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(until - Clock::now());
    if (wait.count() <= 0) continue;
    timespec ts{static_cast<time_t>(wait.count() / 1000000000LL),
                static_cast<long>(wait.count() % 1000000000LL)};
    pollfd p{bus_.fd(), POLLIN, 0};
    ::ppoll(&p, 1, &ts, nullptr);
  }
}

// ------------------------------------------------------------------------------ knobs

void Epos2NodeEmulator::StopHeartbeat(Clock::time_point at) {
  std::lock_guard lock(mutex_);
  heartbeat_stop_at_ = at;
  LogEvent(Clock::now(), "knob", object::kProducerHeartbeatTime, 0, 0, "heartbeat will stop");
}

void Epos2NodeEmulator::ResumeHeartbeat() {
  std::lock_guard lock(mutex_);
  heartbeat_stop_at_.reset();
  heartbeat_stopped_ = false;
  next_heartbeat_ = Clock::now();
  LogEvent(Clock::now(), "knob", object::kProducerHeartbeatTime, 0, 0, "heartbeat resumes");
}

void Epos2NodeEmulator::InjectFault(std::uint16_t error_code, Clock::time_point at) {
  std::lock_guard lock(mutex_);
  injected_fault_ = std::make_pair(error_code, at);
  LogEvent(Clock::now(), "knob", {}, 0, error_code, "fault will be injected");
}

void Epos2NodeEmulator::SetSdoSilent(bool silent) {
  std::lock_guard lock(mutex_);
  sdo_silent_ = silent;
  LogEvent(Clock::now(), "knob", {}, silent, 0, silent ? "SDO silence on" : "SDO silence off");
}

void Epos2NodeEmulator::SetResponseLatency(Clock::duration latency) {
  if (latency.count() < 0)
    throw std::invalid_argument("Epos2NodeEmulator: response latency must be >= 0");
  std::lock_guard lock(mutex_);
  latency_ = latency;
  LogEvent(Clock::now(), "knob", {},
           std::chrono::duration_cast<std::chrono::microseconds>(latency).count(), 0,
           "response latency [us]");
}

Epos2EmulatorSnapshot Epos2NodeEmulator::Snapshot() const {
  std::lock_guard lock(mutex_);
  Epos2EmulatorSnapshot s;
  s.powered = powered_;
  s.nmt_state = nmt_;
  s.state = state_;
  s.statusword = Statusword();
  s.controlword = controlword_;
  s.mode = static_cast<std::int8_t>(od_.Get(object::kModesOfOperationDisplay));
  s.demand = demand_;
  s.measurement = physics_.Measure();
  s.last_error_code = last_error_code_;
  s.faults = faults_;
  s.syncs = syncs_;
  s.rpdos = rpdos_received_;
  s.tpdos = tpdos_sent_;
  s.sdo_requests = sdo_requests_;
  s.sdo_ignored = sdo_ignored_;
  s.heartbeats_sent = heartbeats_sent_;
  s.emcys_sent = emcys_sent_;
  s.heartbeat_stopped = heartbeat_stopped_;
  s.master_heartbeat_lost = master_heartbeat_lost_;
  return s;
}

std::int64_t Epos2NodeEmulator::ObjectValue(ObjectAddress address) const {
  std::lock_guard lock(mutex_);
  return od_.Get(address);
}

}  // namespace forcesync::emulation::devices
