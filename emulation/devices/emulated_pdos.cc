#include "emulation/devices/emulated_pdos.h"

#include <algorithm>
#include <string>

#include "hardware/canopen/cob_id.h"
#include "hardware/canopen/data_type.h"
#include "hardware/canopen/pdo_mapping.h"
#include "hardware/canopen/sdo_abort_code.h"

namespace forcesync::emulation::devices {

using canopen::Access;
using canopen::NmtState;
using canopen::ObjectEntry;
namespace abort_code = canopen::sdo_abort;
namespace cob = canopen::cob_id;

bool EmulatedPdos::Pdo::valid() const { return !(cob_id->value & cob::kPdoInvalid); }
std::uint32_t EmulatedPdos::Pdo::id() const {
  return static_cast<std::uint32_t>(cob_id->value) & 0x7FF;
}

EmulatedPdos::EmulatedPdos(EmulatedNodeLink& link, canopen::ObjectDictionary& od,
                           ShortRpdo short_rpdo)
    : link_(link), od_(od), short_rpdo_(std::move(short_rpdo)) {
  ForEachPdo([this](bool transmit, int n, std::uint16_t comm, std::uint16_t map) {
    Pdo p;
    p.transmit = transmit;
    p.number = n;
    p.cob_id = od_.Find({comm, 1});
    p.type = od_.Find({comm, 2});
    p.inhibit = transmit ? od_.Find({comm, 3}) : nullptr;
    p.count = od_.Find({map, 0});
    for (std::uint8_t s = 1; s <= 8; ++s) p.entry[s - 1] = od_.Find({map, s});
    (transmit ? tpdos_ : rpdos_).push_back(p);
  });
  Resolve();
}

void EmulatedPdos::ForEachPdo(
    const std::function<void(bool transmit, int n, std::uint16_t comm, std::uint16_t map)>& f) {
  for (const auto dir : {canopen::PdoDirection::kReceive, canopen::PdoDirection::kTransmit})
    for (int n = 1; n <= 4; ++n)
      f(dir == canopen::PdoDirection::kTransmit, n, canopen::PdoCommunicationIndex(dir, n),
        canopen::PdoMappingIndex(dir, n));
}

bool EmulatedPdos::IsParameter(canopen::ObjectAddress address) {
  return address.index >= 0x1400 && address.index <= 0x1BFF;
}

void EmulatedPdos::Resolve() {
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

std::uint32_t EmulatedPdos::CheckWrite(const ObjectEntry& e, std::int64_t v, NmtState nmt) const {
  const std::uint16_t index = e.address.index;
  const std::uint8_t sub = e.address.subindex;
  if (!IsParameter(e.address)) return 0;
  // The EPOS2 refuses changes of its PDO parameters while operational.
  if (nmt == NmtState::kOperational) return abort_code::kEpos2WrongNmtState;
  const bool transmit = index >= 0x1800;
  const bool mapping = (index >= 0x1600 && index <= 0x17FF) || index >= 0x1A00;
  const int n = (index & 0x1FF) + 1;
  if (n > 4) return abort_code::kObjectDoesNotExist;
  const Pdo& p = (transmit ? tpdos_ : rpdos_)[static_cast<std::size_t>(n - 1)];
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

void EmulatedPdos::Apply(Pdo& p, const can::CanFrame& f, Clock::time_point now) {
  int offset = 0;
  for (int i = 0; i < p.mapped_count; ++i) {
    ObjectEntry* o = p.mapped[static_cast<std::size_t>(i)];
    const int n = p.size[static_cast<std::size_t>(i)];
    const std::int64_t v = canopen::LoadLittleEndian(&f.data[static_cast<std::size_t>(offset)], n,
                                                     canopen::DataTypeIsSigned(o->type));
    offset += n;
    if (const std::uint32_t code = od_.WriteFromPdo(*o, v))
      link_.Record(now, "rpdo-refused", o->address, v, code,
                   std::string(canopen::SdoAbortCodeText(code)));
  }
}

bool EmulatedPdos::HandleRpdo(const can::CanFrame& f, Clock::time_point now) {
  for (Pdo& p : rpdos_) {
    if (!p.valid() || p.mapped_count == 0 || p.id() != f.id) continue;
    ++rpdos_received_;
    link_.Record(now, "rpdo", {static_cast<std::uint16_t>(f.id), 0}, p.number);
    if (f.dlc < p.bytes) {
      short_rpdo_(now, "RPDO" + std::to_string(p.number) + " with " + std::to_string(f.dlc) +
                           " bytes, mapping needs " + std::to_string(p.bytes));
      return true;
    }
    if (p.type->value <= 240) {
      p.pending = true;
      p.pending_frame = f;
    } else {
      Apply(p, f, now);
    }
    return true;
  }
  return false;
}

can::CanFrame EmulatedPdos::Build(const Pdo& p) const {
  can::CanFrame f = canopen::MakeFrame(p.id(), static_cast<std::uint8_t>(p.bytes));
  int offset = 0;
  for (int i = 0; i < p.mapped_count; ++i) {
    const int n = p.size[static_cast<std::size_t>(i)];
    canopen::StoreLittleEndian(p.mapped[static_cast<std::size_t>(i)]->value, n,
                               &f.data[static_cast<std::size_t>(offset)]);
    offset += n;
  }
  return f;
}

void EmulatedPdos::Transmit(Pdo& p, Clock::time_point now) {
  const can::CanFrame f = Build(p);
  link_.Respond(f, now);
  p.last_sent = f;
  p.sent_once = true;
  p.last_sent_time = now;
  ++tpdos_sent_;
  link_.Record(now, "tpdo", {static_cast<std::uint16_t>(f.id), 0}, p.number);
}

void EmulatedPdos::OnSync(Clock::time_point now) {
  ++syncs_;
  link_.Record(now, "sync");
  for (Pdo& p : rpdos_)
    if (p.pending) {
      p.pending = false;
      Apply(p, p.pending_frame, now);
    }
}

void EmulatedPdos::TransmitSynchronous(Clock::time_point now) {
  for (Pdo& p : tpdos_) {
    if (!p.valid() || p.type->value > 240 || p.mapped_count == 0) continue;
    const int every = std::max<int>(1, static_cast<int>(p.type->value));
    if (++p.sync_counter >= every) {
      p.sync_counter = 0;
      Transmit(p, now);
    }
  }
}

void EmulatedPdos::TransmitOnChange(Clock::time_point now) {
  for (Pdo& p : tpdos_) {  // asynchronous TPDOs: on change, no faster than the inhibit time
    if (!p.valid() || p.type->value < 254 || p.mapped_count == 0) continue;
    const can::CanFrame t = Build(p);
    const auto inhibit = std::chrono::microseconds(100 * p.inhibit->value);
    if ((!p.sent_once || !(t == p.last_sent)) &&
        (!p.sent_once || now - p.last_sent_time >= inhibit))
      Transmit(p, now);
  }
}

}  // namespace forcesync::emulation::devices
