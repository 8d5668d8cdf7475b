#include "emulation/devices/netft_box_emulator.h"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "hardware/netft/netft_error.h"
#include "hardware/netft/netft_status.h"
#include "hardware/netft/udp_endpoint.h"

namespace forcesync::emulation::devices {

using netft::EncodeRdtRecord;
using netft::Ipv4Endpoint;
using netft::kRdtRecordSize;
using netft::kRdtRequestSize;
using netft::LocalPort;
using netft::NetFtError;
using netft::NetFtWrench;
using netft::OpenBoundUdpSocket;
using netft::ParseRdtRequest;
using netft::RdtCommand;
using netft::RdtRecord;
using netft::RdtRequest;
namespace status_bit = netft::status_bit;
namespace {

constexpr int kMaxBurst = 100;  // records one Service() call may catch up before it skips ahead

[[noreturn]] void Refuse(const std::string& what) {
  throw std::invalid_argument("NetFtBoxEmulator: " + what);
}

void CheckFraction(double value, const char* name) {
  if (!(value >= 0.0 && value <= 1.0)) {
    Refuse(std::string(name) + " = " + std::to_string(value) + "; allowed: [0, 1]");
  }
}

std::int32_t SubtractSaturating(std::int32_t a, std::int32_t b) {
  const std::int64_t d = std::int64_t{a} - std::int64_t{b};
  if (d > std::numeric_limits<std::int32_t>::max()) return std::numeric_limits<std::int32_t>::max();
  if (d < std::numeric_limits<std::int32_t>::min()) return std::numeric_limits<std::int32_t>::min();
  return static_cast<std::int32_t>(d);
}

}  // namespace

NetFtBoxEmulator::NetFtBoxEmulator(Options options, WrenchSource source)
    : options_(std::move(options)), source_(std::move(source)), rng_(options_.seed) {
  if (!source_) Refuse("no wrench source");
  if (!(options_.rate_hz > 0.0 && options_.rate_hz <= 10000.0)) {
    Refuse("rate_hz = " + std::to_string(options_.rate_hz) + "; allowed: (0, 10000]");
  }
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(options_.range.force_N[i]) && options_.range.force_N[i] > 0.0) ||
        !(std::isfinite(options_.range.torque_Nm[i]) && options_.range.torque_Nm[i] > 0.0)) {
      Refuse("range must be finite and > 0 on every axis");
    }
  }
  if (options_.max_latency < std::chrono::microseconds::zero() ||
      options_.max_latency > std::chrono::seconds(10)) {
    Refuse("max_latency = " + std::to_string(options_.max_latency.count()) +
           " us; allowed: [0, 10 s]");
  }
  period_ = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options_.rate_hz));
  if (period_ <= Clock::duration::zero()) period_ = Clock::duration(1);
  // Room for every record in flight at the largest latency, plus the held-back one.
  const double in_flight =
      std::ceil(options_.rate_hz * std::chrono::duration<double>(options_.max_latency).count());
  delayed_.resize(static_cast<std::size_t>(in_flight) + 2 * kMaxBurst + 2);

  const sockaddr_in local =
      Ipv4Endpoint(options_.bind_host, options_.port, "NetFtBoxEmulator bind_host");
  socket_ = OpenBoundUdpSocket(local, "NetFtBoxEmulator");
  port_ = LocalPort(socket_);
  wake_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_ < 0) {
    ::close(socket_);
    throw NetFtError(std::string("NetFtBoxEmulator: eventfd failed: ") + std::strerror(errno));
  }
}

NetFtBoxEmulator::~NetFtBoxEmulator() {
  if (socket_ >= 0) ::close(socket_);
  if (wake_ >= 0) ::close(wake_);
}

void NetFtBoxEmulator::SetFaults(const Faults& faults) {
  CheckFraction(faults.drop_fraction, "drop_fraction");
  CheckFraction(faults.reorder_fraction, "reorder_fraction");
  if (faults.latency < std::chrono::microseconds::zero() || faults.latency > options_.max_latency) {
    Refuse("latency = " + std::to_string(faults.latency.count()) + " us; allowed: [0, " +
           std::to_string(options_.max_latency.count()) + "] us (Options::max_latency)");
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    faults_ = faults;
  }
  const std::uint64_t one = 1;
  const ssize_t ignored = ::write(wake_, &one, sizeof one);  // new deadlines for Run()
  (void)ignored;
}

NetFtBoxEmulator::Faults NetFtBoxEmulator::faults() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return faults_;
}

NetFtBoxEmulator::Stats NetFtBoxEmulator::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stats s = stats_;
  s.streaming = streaming_;
  s.rdt_sequence = rdt_sequence_;
  return s;
}

double NetFtBoxEmulator::Uniform() {
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng_);
}

NetFtWrench NetFtBoxEmulator::ClampedWrench(Clock::time_point t, bool* saturated) {
  NetFtWrench w = source_(t);
  auto clamp = [saturated](double* v, double limit) {
    if (std::isnan(*v)) {
      *v = 0.0;
      *saturated = true;
    } else if (*v > limit) {
      *v = limit;
      *saturated = true;
    } else if (*v < -limit) {
      *v = -limit;
      *saturated = true;
    }
  };
  for (int i = 0; i < 3; ++i) {
    clamp(&w.force_N[i], options_.range.force_N[i]);
    clamp(&w.torque_Nm[i], options_.range.torque_Nm[i]);
  }
  return w;
}

void NetFtBoxEmulator::SendRecord(const RdtRecord& record, const sockaddr_in& to) {
  std::uint8_t bytes[kRdtRecordSize];
  EncodeRdtRecord(record, bytes);
  for (;;) {
    const ssize_t n = ::sendto(socket_, bytes, sizeof bytes, 0,
                               reinterpret_cast<const sockaddr*>(&to), sizeof to);
    if (n == static_cast<ssize_t>(sizeof bytes)) {
      ++stats_.records_sent;
      return;
    }
    if (n < 0 && errno == EINTR) continue;
    ++stats_.send_failures;  // EAGAIN, or the client went away (ICMP): the record is lost
    return;
  }
}

void NetFtBoxEmulator::Emit(const RdtRecord& record, Clock::time_point due) {
  if (faults_.latency == std::chrono::microseconds::zero()) {
    SendRecord(record, target_);
    return;
  }
  if (delayed_size_ == delayed_.size()) {
    ++stats_.delay_overflows;
    return;
  }
  Delayed& slot = delayed_[(delayed_head_ + delayed_size_) % delayed_.size()];
  slot.send_at = due + faults_.latency;
  slot.record = record;
  slot.to = target_;
  ++delayed_size_;
}

void NetFtBoxEmulator::ReleaseHeld(Clock::time_point now) {
  if (held_) {
    Emit(*held_, now);
    held_.reset();
  }
}

void NetFtBoxEmulator::Produce(Clock::time_point due) {
  ++rdt_sequence_;
  ++ft_sequence_;
  const bool last = remaining_ > 0 && --remaining_ == 0;
  if (last) streaming_ = false;
  bool saturated = faults_.saturate;
  const NetFtWrench w = ClampedWrench(due, &saturated);
  RdtRecord record;
  record.rdt_sequence = rdt_sequence_;
  record.ft_sequence = ft_sequence_;
  const auto counts = options_.calibration.ToCounts(w);
  for (int i = 0; i < 6; ++i) record.counts[i] = SubtractSaturating(counts[i], bias_[i]);
  if (saturated) {
    record.status = status_bit::kErrorSummary | status_bit::kSaturationOrAdError;
    ++stats_.records_saturated;
  }
  if (faults_.drop_fraction > 0.0 && Uniform() < faults_.drop_fraction) {
    ++stats_.records_dropped;
  } else if (!held_ && !last && faults_.reorder_fraction > 0.0 &&
             Uniform() < faults_.reorder_fraction) {
    held_ = record;
    ++stats_.records_reordered;
    return;
  } else {
    Emit(record, due);
  }
  ReleaseHeld(due);
}

void NetFtBoxEmulator::ReadRequests(Clock::time_point now) {
  for (int i = 0; i < 64; ++i) {
    std::uint8_t bytes[kRdtRequestSize + 1];
    sockaddr_in from{};
    socklen_t from_length = sizeof from;
    const ssize_t n = ::recvfrom(socket_, bytes, sizeof bytes, MSG_TRUNC,
                                 reinterpret_cast<sockaddr*>(&from), &from_length);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return;
      continue;  // an ICMP error of an earlier record
    }
    RdtRequest request;
    if (!ParseRdtRequest(bytes, static_cast<std::size_t>(n), &request)) {
      ++stats_.bad_requests;
      continue;
    }
    switch (static_cast<RdtCommand>(request.command)) {
      case RdtCommand::kStartRealTimeStreaming:
        ++stats_.start_requests;
        held_.reset();
        stalled_ = false;
        target_ = from;
        streaming_ = true;
        remaining_ = request.sample_count;
        rdt_sequence_ = 0;
        next_due_ = now;
        break;
      case RdtCommand::kStopStreaming:
        ++stats_.stop_requests;
        ReleaseHeld(now);
        streaming_ = false;
        break;
      case RdtCommand::kSetSoftwareBias: {
        ++stats_.bias_requests;
        bool saturated = false;
        bias_ = options_.calibration.ToCounts(ClampedWrench(now, &saturated));
        break;
      }
      default:
        ++stats_.bad_requests;
        break;
    }
  }
}

void NetFtBoxEmulator::SendDue(Clock::time_point now) {
  while (delayed_size_ > 0 && delayed_[delayed_head_].send_at <= now) {
    const Delayed& d = delayed_[delayed_head_];
    SendRecord(d.record, d.to);
    delayed_head_ = (delayed_head_ + 1) % delayed_.size();
    --delayed_size_;
  }
}

void NetFtBoxEmulator::Service(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  ReadRequests(now);
  if (streaming_) {
    if (faults_.stall) {
      stalled_ = true;  // a frozen box: nothing produced (nor numbered)
    } else {
      // Resume fresh: nothing fell due while frozen, so the first record after a stall is due
      // now. (Rescheduling in the stalled passes alone is not enough: a loop that has nothing
      // else to do may not run Service() between the passes that set and clear the stall, and
      // would then emit the frozen period's records in a burst.)
      if (stalled_) next_due_ = now;
      stalled_ = false;
      int burst = 0;
      while (streaming_ && next_due_ <= now && burst < kMaxBurst) {
        Produce(next_due_);
        next_due_ += period_;
        ++burst;
      }
      if (streaming_ && next_due_ <= now) {
        ++stats_.schedule_slips;
        next_due_ = now + period_;
      }
    }
  }
  if (!streaming_) ReleaseHeld(now);
  SendDue(now);
}

NetFtBoxEmulator::Clock::time_point NetFtBoxEmulator::next_deadline() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Clock::time_point t = Clock::time_point::max();
  if (streaming_ && !faults_.stall) t = next_due_;
  if (delayed_size_ > 0 && delayed_[delayed_head_].send_at < t) t = delayed_[delayed_head_].send_at;
  return t;
}

void NetFtBoxEmulator::Run() {
  while (!stop_.load()) {
    const Clock::time_point deadline = next_deadline();
    pollfd fds[2] = {{socket_, POLLIN, 0}, {wake_, POLLIN, 0}};
    timespec ts{};
    timespec* timeout = nullptr;
    if (deadline != Clock::time_point::max()) {
      const auto now = Clock::now();
      const auto left = deadline > now ? deadline - now : Clock::duration::zero();
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      ts.tv_sec = static_cast<time_t>(ns / 1000000000);
      ts.tv_nsec = static_cast<long>(ns % 1000000000);
      timeout = &ts;
    }
    const int n = ::ppoll(fds, 2, timeout, nullptr);
    if (n < 0 && errno != EINTR) {
      throw NetFtError(std::string("NetFtBoxEmulator: ppoll failed: ") + std::strerror(errno));
    }
    if (n > 0 && (fds[1].revents & POLLIN)) {
      std::uint64_t count = 0;
      const ssize_t ignored = ::read(wake_, &count, sizeof count);
      (void)ignored;
    }
    if (stop_.load()) break;
    Service(Clock::now());
  }
}

void NetFtBoxEmulator::RequestStop() {
  stop_.store(true);
  const std::uint64_t one = 1;
  const ssize_t ignored = ::write(wake_, &one, sizeof one);
  (void)ignored;
}

}  // namespace forcesync::emulation::devices
