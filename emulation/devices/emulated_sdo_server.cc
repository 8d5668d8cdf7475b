#include "emulation/devices/emulated_sdo_server.h"

#include <string>
#include <vector>

#include "emulation/devices/emulated_pdos.h"
#include "hardware/canopen/cob_id.h"
#include "hardware/canopen/pdo_mapping.h"
#include "hardware/canopen/sdo_abort_code.h"
#include "hardware/canopen/sdo_protocol.h"
#include "hardware/epos2/epos2_config.h"
#include "hardware/epos2/epos2_objects.h"

namespace forcesync::emulation::devices {

using canopen::Access;
using canopen::DataType;
using canopen::ObjectAddress;
using canopen::ObjectEntry;
using hardware::epos2::Epos2Mode;
using hardware::epos2::kEpos2DeviceType;
using hardware::epos2::kMaxonVendorId;
namespace abort_code = canopen::sdo_abort;
namespace cob = canopen::cob_id;
namespace object = hardware::epos2::object;

EmulatedSdoServer::EmulatedSdoServer(EmulatedNodeLink& link, const Epos2EmulatorConfig& config)
    : link_(link), sdo_(od_, config.node_id), silent_(config.sdo_silent) {
  Build(config);
}

void EmulatedSdoServer::Build(const Epos2EmulatorConfig& config) {
  const std::uint8_t id = config.node_id;
  using DT = DataType;
  od_.Add(object::kDeviceType, "Device Type", DT::kUnsigned32, Access::kConst, kEpos2DeviceType);
  od_.Add(object::kErrorRegister, "Error Register", DT::kUnsigned8, Access::kReadOnly, 0);
  od_.Add(object::kErrorHistoryCount, "Error History: Number of Errors", DT::kUnsigned8,
          Access::kReadWrite, 0, false, 0, 5);
  for (std::uint8_t s = 1; s <= 5; ++s)
    od_.Add({0x1003, s}, "Error History", DT::kUnsigned32, Access::kReadOnly, 0);
  od_.Add(object::kCobIdSync, "COB-ID SYNC Message", DT::kUnsigned32, Access::kReadWrite, 0x80,
          false, 0x80, 0x7FF);
  od_.AddString(object::kDeviceName, "Manufacturer Device Name", config.device_name);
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
          config.product_code);
  od_.Add({0x1018, 3}, "Revision Number", DT::kUnsigned32, Access::kConst, 0);
  od_.Add({0x1018, 4}, "Serial Number", DT::kUnsigned32, Access::kConst, config.serial_number);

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
  EmulatedPdos::ForEachPdo([&](bool transmit, int n, std::uint16_t comm, std::uint16_t map) {
    const Default& d = transmit ? tpdo_defaults[n - 1] : rpdo_defaults[n - 1];
    const std::string name =
        std::string(transmit ? "Transmit" : "Receive") + " PDO " + std::to_string(n);
    od_.Add({comm, 0}, name + " Parameter: Number of Entries", DT::kUnsigned8, Access::kConst,
            transmit ? 3 : 2);
    od_.Add({comm, 1}, name + " Parameter: COB-ID", DT::kUnsigned32, Access::kReadWrite, d.cob);
    od_.Add({comm, 2}, name + " Parameter: Transmission Type", DT::kUnsigned8, Access::kReadWrite,
            d.type);
    if (transmit)
      od_.Add({comm, 3}, name + " Parameter: Inhibit Time", DT::kUnsigned16, Access::kReadWrite, 0);
    od_.Add({map, 0}, name + " Mapping: Number of Mapped Objects", DT::kUnsigned8,
            Access::kReadWrite, static_cast<std::int64_t>(d.map.size()), false, 0, 8);
    for (std::uint8_t s = 1; s <= 8; ++s)
      od_.Add({map, s}, name + " Mapping: Object " + std::to_string(s), DT::kUnsigned32,
              Access::kReadWrite, s <= d.map.size() ? d.map[s - 1] : 0);
  });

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
          Access::kReadWrite, config.units.encoder_lines_per_revolution, false, 16, 2500000);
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
}

std::uint32_t EmulatedSdoServer::CheckValue(const ObjectEntry& e, std::int64_t v) const {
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

bool EmulatedSdoServer::IsRequest(const can::CanFrame& frame) const {
  return frame.id == cob::kSdoClientToServer + link_.node_id();
}

void EmulatedSdoServer::HandleRequest(const can::CanFrame& f, Clock::time_point now,
                                      canopen::NmtState nmt) {
  ++requests_;
  const ObjectAddress a = canopen::sdo::GetMultiplexer(f);
  if (nmt == canopen::NmtState::kStopped || silent_) {
    ++ignored_;
    link_.Record(now, "sdo-ignored", a, 0, 0, silent_ ? "SDO silence knob" : "NMT stopped");
    return;
  }
  can::CanFrame response;
  if (!sdo_.HandleRequest(f, now, &response)) return;
  const std::uint8_t ccs = canopen::sdo::CommandSpecifier(f.data[0]);
  if (canopen::sdo::CommandSpecifier(response.data[0]) == canopen::sdo::kCsAbort) {
    const std::uint32_t code = canopen::sdo::AbortCodeOf(response);
    link_.Record(now, "sdo-abort", canopen::sdo::GetMultiplexer(response), 0, code,
                 std::string(canopen::SdoAbortCodeText(code)));
  } else if (ccs == canopen::sdo::kCcsInitiateDownload) {
    const ObjectEntry* e = od_.Find(a);
    link_.Record(now, "sdo-download", a, e ? e->value : 0, 0, e ? e->name : std::string());
  } else if (ccs == canopen::sdo::kCcsInitiateUpload) {
    const ObjectEntry* e = od_.Find(a);
    link_.Record(now, "sdo-upload", a, e ? e->value : 0, 0, e ? e->name : std::string());
  }
  link_.Respond(response, now);
}

void EmulatedSdoServer::Poll(Clock::time_point now) {
  can::CanFrame abort;
  if (!sdo_.Poll(now, &abort)) return;
  link_.Record(now, "sdo-abort", canopen::sdo::GetMultiplexer(abort), 0, abort_code::kTimeout,
               "segmented transfer abandoned by the client");
  link_.Respond(abort, now);
}

}  // namespace forcesync::emulation::devices
