#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hardware/canopen/canopen_master.h"
#include "hardware/canopen/object_address.h"

namespace forcesync::hardware::canopen {

/// SDO transfers to one node of a CanOpenMaster, one after the other, without blocking: what a
/// start-up (identity checks, configuration written and read back) is, for a caller whose own
/// loop must stay in charge — it keeps its timers, watches other devices, and may stop between
/// two polls (a stop request) without waiting for the sequence.
///
///   SdoSequence s(master, node, {SdoSequence::Read({0x1000, 0}), SdoSequence::Write(...)});
///   s.Begin(now);
///   while (s.Step(now) == SdoSequence::Status::kInProgress) { /* wait on the bus, Poll */ }
///
/// Step(now), called whenever the master has polled (a frame arrived or a timer fell due), starts
/// the next transfer when the previous one was confirmed; a transfer's confirmation is waited for
/// as the master's SDO client does (CanOpenMasterConfig::sdo_timeout per confirmation), so the
/// sequence needs no timer of its own. Steps: read an integer (1..4 bytes, an optional check of
/// its value), read a string, write an integer and read it back (compared over its size). The
/// first failure ends it: error() names the node, the object and the cause — the server's abort
/// code decoded, a timeout, a value the check refused, a read-back that differs. A transfer the
/// node's client is busy with when a step is due (one left by an abandoned sequence) is waited
/// out first. Allocates only when made and when a step fails.
class SdoSequence {
 public:
  using Clock = std::chrono::steady_clock;
  /// A check of a value read: "" accepts it, anything else is the failure's sentence.
  using Check = std::function<std::string(std::int64_t value)>;

  /// One transfer of the sequence (made by Read, ReadString, WriteAndReadBack).
  struct Item {
    enum class Kind : std::uint8_t { kRead, kReadString, kWriteAndReadBack };
    Kind kind = Kind::kRead;
    ObjectAddress address{};
    std::int64_t value = 0;  ///< kWriteAndReadBack: the value (its low `size` bytes)
    int size = 4;            ///< kWriteAndReadBack: 1, 2 or 4
    bool is_signed = false;  ///< kRead: sign-extend the value read
    std::string purpose;     ///< said with a failure of this step ("" for none)
    Check check;             ///< kRead: may be empty
  };
  static Item Read(ObjectAddress address, bool is_signed = false, Check check = {});
  static Item ReadString(ObjectAddress address);
  static Item WriteAndReadBack(ObjectAddress address, std::int64_t value, int size,
                               std::string purpose);

  enum class Status : std::uint8_t { kIdle, kInProgress, kDone, kFailed };

  /// `node` must have been added to `master`, which must outlive the sequence.
  SdoSequence(CanOpenMaster& master, std::uint8_t node, std::vector<Item> steps);

  void Begin(Clock::time_point now);
  Status Step(Clock::time_point now);
  Status status() const { return status_; }
  /// The failure ("" unless kFailed) and its SDO abort code (0 if none).
  const std::string& error() const { return error_; }
  std::uint32_t abort_code() const { return abort_code_; }
  /// What read step `i` read (after it completed).
  std::int64_t value(std::size_t i) const { return values_.at(i); }
  const std::string& text(std::size_t i) const { return texts_.at(i); }
  std::size_t steps_done() const { return index_; }
  std::size_t size() const { return steps_.size(); }

 private:
  // Starts the transfer the current step needs next; false if it could not be sent.
  bool StartTransfer(Clock::time_point now);
  // The current transfer was confirmed (or failed): checks it, moves on.
  void Finish();
  void Fail(std::string why, std::uint32_t abort_code);

  CanOpenMaster& master_;
  std::uint8_t node_;
  std::vector<Item> steps_;
  std::vector<std::int64_t> values_;
  std::vector<std::string> texts_;
  Status status_ = Status::kIdle;
  std::size_t index_ = 0;
  bool reading_back_ = false;  // kWriteAndReadBack: the download is done, the upload is next
  bool in_flight_ = false;
  std::uint64_t transfer_ = 0;  // the client's transfers_started() of ours
  std::string error_;
  std::uint32_t abort_code_ = 0;
};

}  // namespace forcesync::hardware::canopen
