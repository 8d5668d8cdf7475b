#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "emulation/devices/emulated_node_link.h"
#include "hardware/canopen/nmt.h"
#include "hardware/canopen/object_dictionary.h"

namespace forcesync::emulation::devices {

/// SYNC and the PDOs of one emulated node: RPDO1..4 and TPDO1..4 exactly as mapped in the
/// dictionary's 0x1400–0x1BFF, with CiA 301's rules and the EPOS2's.
///
/// Mapping (CheckWrite, offered every write of 0x1400–0x1BFF before it lands): refused with the
/// EPOS2's 0x0F00FFC0 "wrong NMT state" while operational; a mapping entry only while the PDO
/// does not exist (COB-ID bit 31) and its count is 0 (0x06010000); unknown objects 0x06020000,
/// objects that cannot be mapped in that direction 0x06040041, a bit length that is not the
/// object's 0x06040043, more than 8 objects or 64 bits 0x06040042; a new COB-ID for a valid PDO,
/// a 29-bit one, or a transmission type other than 0..240, 254, 255: 0x06090030. Resolve()
/// re-reads the mappings after such a write (and after a reset).
///
/// Exchange (only while operational, the caller checks): a synchronous RPDO (type ≤ 240) is held
/// until the next SYNC (OnSync applies it), an asynchronous one applied on arrival; each mapped
/// object is written through the dictionary (its range and hooks apply, "rpdo-refused" logged
/// when it refuses). An RPDO shorter than its mapping is not applied: `short_rpdo` is told (the
/// EPOS2 faults with 0x8210). TransmitSynchronous() sends every synchronous TPDO due at this
/// SYNC (every n-th for type n) with the dictionary's values of that instant; TransmitOnChange()
/// the asynchronous TPDOs (254, 255) whose bytes changed, not faster than their inhibit time
/// (0x1800:03, 100 µs units). TPDOs leave through the link's Respond (the latency knob delays
/// them). Logged: "sync", "rpdo", "tpdo" (without detail: they come at 1 kHz). Not thread-safe.
class EmulatedPdos {
 public:
  using Clock = std::chrono::steady_clock;
  /// An RPDO arrived shorter than its mapping: `why` names it.
  using ShortRpdo = std::function<void(Clock::time_point now, const std::string& why)>;

  /// `od` must hold the parameters of the eight PDOs (EmulatedSdoServer's dictionary does).
  EmulatedPdos(EmulatedNodeLink& link, canopen::ObjectDictionary& od, ShortRpdo short_rpdo);

  /// Calls `f(transmit, n, communication index, mapping index)` for RPDO1..4, then TPDO1..4.
  static void ForEachPdo(
      const std::function<void(bool transmit, int n, std::uint16_t comm, std::uint16_t map)>& f);
  /// True for the PDO parameter objects 0x1400–0x1BFF.
  static bool IsParameter(canopen::ObjectAddress address);
  /// The rules above for a write of `value` to `entry` (a PDO parameter); 0 accepts.
  std::uint32_t CheckWrite(const canopen::ObjectEntry& entry, std::int64_t value,
                           canopen::NmtState nmt) const;
  void Resolve();

  void OnSync(Clock::time_point now);
  void TransmitSynchronous(Clock::time_point now);
  /// True if `frame` (a data frame) is one of the mapped, valid RPDOs (handled then).
  bool HandleRpdo(const can::CanFrame& frame, Clock::time_point now);
  void TransmitOnChange(Clock::time_point now);

  std::uint64_t syncs() const { return syncs_; }
  std::uint64_t rpdos_received() const { return rpdos_received_; }
  std::uint64_t tpdos_sent() const { return tpdos_sent_; }

 private:
  struct Pdo {
    bool transmit = false;
    int number = 1;
    canopen::ObjectEntry* cob_id = nullptr;
    canopen::ObjectEntry* type = nullptr;
    canopen::ObjectEntry* inhibit = nullptr;  // TPDO only
    canopen::ObjectEntry* count = nullptr;
    std::array<canopen::ObjectEntry*, 8> entry{};
    // The mapping in force (resolved when it is written).
    std::array<canopen::ObjectEntry*, 8> mapped{};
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

    bool valid() const;
    std::uint32_t id() const;
  };

  void Apply(Pdo& pdo, const can::CanFrame& frame, Clock::time_point now);
  can::CanFrame Build(const Pdo& pdo) const;
  void Transmit(Pdo& pdo, Clock::time_point now);

  EmulatedNodeLink& link_;
  canopen::ObjectDictionary& od_;
  ShortRpdo short_rpdo_;
  std::vector<Pdo> rpdos_;
  std::vector<Pdo> tpdos_;
  std::uint64_t syncs_ = 0;
  std::uint64_t rpdos_received_ = 0;
  std::uint64_t tpdos_sent_ = 0;
};

}  // namespace forcesync::emulation::devices
