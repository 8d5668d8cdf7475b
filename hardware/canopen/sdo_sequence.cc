#include "hardware/canopen/sdo_sequence.h"

#include <cstdio>
#include <utility>

namespace forcesync::hardware::canopen {

namespace {
std::int64_t Mask(std::int64_t v, int size) {
  return size >= 8 ? v : (v & ((std::int64_t{1} << (8 * size)) - 1));
}
}  // namespace

SdoSequence::Item SdoSequence::Read(ObjectAddress address, bool is_signed, Check check) {
  Item s;
  s.kind = Item::Kind::kRead;
  s.address = address;
  s.is_signed = is_signed;
  s.check = std::move(check);
  return s;
}

SdoSequence::Item SdoSequence::ReadString(ObjectAddress address) {
  Item s;
  s.kind = Item::Kind::kReadString;
  s.address = address;
  return s;
}

SdoSequence::Item SdoSequence::WriteAndReadBack(ObjectAddress address, std::int64_t value, int size,
                                                std::string purpose) {
  Item s;
  s.kind = Item::Kind::kWriteAndReadBack;
  s.address = address;
  s.value = value;
  s.size = size;
  s.purpose = std::move(purpose);
  return s;
}

SdoSequence::SdoSequence(CanOpenMaster& master, std::uint8_t node, std::vector<Item> steps)
    : master_(master),
      node_(node),
      steps_(std::move(steps)),
      values_(steps_.size(), 0),
      texts_(steps_.size()) {
  master_.sdo(node_);  // std::out_of_range now, for a node that was not added
}

void SdoSequence::Begin(Clock::time_point) {
  status_ = Status::kInProgress;
  index_ = 0;
  reading_back_ = false;
  in_flight_ = false;
  error_.clear();
  abort_code_ = 0;
}

void SdoSequence::Fail(std::string why, std::uint32_t abort_code) {
  status_ = Status::kFailed;
  error_ = std::move(why);
  abort_code_ = abort_code;
}

bool SdoSequence::StartTransfer(Clock::time_point now) {
  SdoClient& c = master_.sdo(node_);
  const Item& s = steps_[index_];
  const auto timeout = master_.config().sdo_timeout;
  const bool started = s.kind == Item::Kind::kWriteAndReadBack && !reading_back_
                           ? c.StartDownloadValue(s.address, s.value, s.size, timeout, now)
                           : c.StartUpload(s.address, timeout, now);
  if (!started) return false;
  in_flight_ = true;
  transfer_ = c.transfers_started();
  return true;
}

void SdoSequence::Finish() {
  SdoClient& c = master_.sdo(node_);
  in_flight_ = false;
  const Item& s = steps_[index_];
  const std::string with_purpose = s.purpose.empty() ? "" : " (" + s.purpose + ")";
  if (c.status() != SdoStatus::kSucceeded) {
    // The purpose goes with the write itself; its read-back is named by the object alone.
    Fail(c.Describe() + (reading_back_ ? "" : with_purpose), c.abort_code());
    return;
  }
  if (s.kind == Item::Kind::kReadString) {
    const auto d = c.data();
    texts_[index_] = std::string(d.begin(), d.end());
  } else if (s.kind == Item::Kind::kWriteAndReadBack && !reading_back_) {
    reading_back_ = true;
    return;
  } else {
    if (c.data().size() < 1 || c.data().size() > 4) {
      Fail(c.Describe() + ": expected a 1 .. 4 byte integer, got " +
               std::to_string(c.data().size()) + " bytes",
           0);
      return;
    }
    const std::int64_t v = c.value(s.is_signed);
    values_[index_] = v;
    if (s.kind == Item::Kind::kWriteAndReadBack && Mask(v, s.size) != Mask(s.value, s.size)) {
      char text[96];
      std::snprintf(text, sizeof text, " read back 0x%llX after writing 0x%llX",
                    static_cast<unsigned long long>(Mask(v, s.size)),
                    static_cast<unsigned long long>(Mask(s.value, s.size)));
      Fail(ToString(s.address) + with_purpose + text, 0);
      return;
    }
    if (s.check) {
      std::string problem = s.check(v);
      if (!problem.empty()) {
        Fail(std::move(problem), 0);
        return;
      }
    }
  }
  reading_back_ = false;
  ++index_;
}

SdoSequence::Status SdoSequence::Step(Clock::time_point now) {
  SdoClient& c = master_.sdo(node_);
  while (status_ == Status::kInProgress) {
    if (in_flight_) {
      // Ours until the client starts another transfer; confirmed when it is no longer busy.
      if (c.busy() && c.transfers_started() == transfer_) return status_;
      Finish();
      continue;
    }
    if (index_ == steps_.size()) {
      status_ = Status::kDone;
      break;
    }
    if (c.busy()) return status_;  // a transfer left by someone else: it ends by itself
    if (!StartTransfer(now)) Fail(c.Describe(), 0);
  }
  return status_;
}

}  // namespace forcesync::hardware::canopen
