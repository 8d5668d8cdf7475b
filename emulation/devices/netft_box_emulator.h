#pragma once

#include <netinet/in.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "hardware/netft/netft_calibration.h"
#include "hardware/netft/rdt_protocol.h"

namespace forcesync::emulation::devices {

namespace netft = hardware::netft;

/// Plays an ATI Net F/T box on a UDP port: answers RDT requests (hardware/netft/rdt_protocol.h) as
/// the box does and streams records, so that netft::NetFtClient — or any RDT program — can be run
/// without the sensor.
///
/// - Start (0x0002, count N): streams to the requester's address and port, one record per period
///   (rate_hz), N records (0: until Stop); rdt_sequence restarts at 1 with each start request,
///   ft_sequence (the box's internal sample counter) runs on across requests. A new start request
///   retargets the stream (one client at a time, as the box).
/// - Stop (0x0000): no more records. Set software bias (0x0042): the current reading becomes the
///   zero of later records. Anything else (wrong length, header ≠ 0x1234, other commands) is
///   ignored and counted in bad_requests.
/// - The wrench comes from `source(t)` in SI units at each record's due time t (called with the
///   emulator's lock held: it must not call back into the emulator; it should not allocate).
///   Each axis is clamped to ±Options::range; a clamped record carries status 0x80020000
///   (error summary | transducer saturation), as the box reports a saturated gauge.
///
/// Fault injection (SetFaults, any time, from any thread):
///   drop_fraction     each record is lost with this probability (numbered but never sent: the
///                     client sees a gap); seeded by Options::seed, so runs repeat exactly;
///   reorder_fraction  a record is held back with this probability and sent after the next one;
///   stall             no records at all (none numbered either) until cleared: a frozen box;
///                     the first record after it is due at the first Service() that sees it
///                     cleared (no burst for the frozen period);
///   saturate          every record saturated (status 0x80020000, wrench clamped) as if
///                     overloaded;
///   latency           each record leaves this long after its due time (≤ Options::max_latency).
///
/// Event-driven: Service(now) handles waiting requests and sends what is due, without blocking;
/// next_deadline() says when it must run again; Run() is a poll loop over both (no busy waiting)
/// for a thread of its own, ended by RequestStop(). Nothing allocates after construction.
class NetFtBoxEmulator {
 public:
  using Clock = std::chrono::steady_clock;
  using WrenchSource = std::function<netft::NetFtWrench(Clock::time_point)>;

  struct Options {
    std::string bind_host = "127.0.0.1";   ///< numeric IPv4 address to listen on
    std::uint16_t port = netft::kRdtPort;  ///< 0: any free port (see port())
    double rate_hz = 1000.0;               ///< RDT output rate, (0, 10000] (the box: up to 7000)
    netft::NetFtCalibration calibration;
    netft::NetFtWrench range = DefaultRange();       ///< per-axis saturation limits, each > 0
    std::chrono::microseconds max_latency{1000000};  ///< largest Faults::latency, [0, 10 s]
    std::uint32_t seed = 1;
    /// ±500 N and ±20 N·m on every axis.
    static netft::NetFtWrench DefaultRange() { return {{500.0, 500.0, 500.0}, {20.0, 20.0, 20.0}}; }
  };

  struct Faults {
    double drop_fraction = 0.0;     ///< [0, 1]
    double reorder_fraction = 0.0;  ///< [0, 1]
    bool stall = false;
    bool saturate = false;
    std::chrono::microseconds latency{0};  ///< [0, max_latency]
  };

  struct Stats {
    std::uint64_t start_requests = 0;
    std::uint64_t stop_requests = 0;
    std::uint64_t bias_requests = 0;
    std::uint64_t bad_requests = 0;
    std::uint64_t records_sent = 0;
    std::uint64_t records_dropped = 0;    ///< by drop_fraction
    std::uint64_t records_reordered = 0;  ///< held back by reorder_fraction
    std::uint64_t records_saturated = 0;
    std::uint64_t delay_overflows = 0;  ///< records lost because the latency queue was full
    std::uint64_t send_failures = 0;    ///< the socket refused a record
    std::uint64_t schedule_slips = 0;   ///< Service() ran so late that due records were skipped
    bool streaming = false;
    std::uint32_t rdt_sequence = 0;  ///< of the last record produced
  };

  /// Binds the port. Throws std::invalid_argument for a bad option (naming it and its range) and
  /// NetFtError if the port cannot be bound.
  NetFtBoxEmulator(Options options, WrenchSource source);
  ~NetFtBoxEmulator();
  NetFtBoxEmulator(const NetFtBoxEmulator&) = delete;
  NetFtBoxEmulator& operator=(const NetFtBoxEmulator&) = delete;

  std::uint16_t port() const { return port_; }
  int fd() const { return socket_; }

  /// Throws std::invalid_argument for values out of range.
  void SetFaults(const Faults& faults);
  Faults faults() const;
  Stats stats() const;

  void Service(Clock::time_point now);
  /// When Service() has something to do next, or Clock::time_point::max() if it only waits for
  /// requests.
  Clock::time_point next_deadline() const;
  /// Serves until RequestStop(); call from one thread.
  void Run();
  /// Thread-safe; Run() returns soon after.
  void RequestStop();

 private:
  struct Delayed {
    Clock::time_point send_at;
    netft::RdtRecord record;
    sockaddr_in to;
  };

  void ReadRequests(Clock::time_point now);
  void Produce(Clock::time_point due);
  void Emit(const netft::RdtRecord& record, Clock::time_point due);
  void SendRecord(const netft::RdtRecord& record, const sockaddr_in& to);
  void SendDue(Clock::time_point now);
  void ReleaseHeld(Clock::time_point now);
  // The source's wrench clamped to the range; sets *saturated when clamped.
  netft::NetFtWrench ClampedWrench(Clock::time_point t, bool* saturated);
  double Uniform();

  Options options_;
  WrenchSource source_;
  int socket_ = -1;
  int wake_ = -1;  // eventfd: SetFaults()/RequestStop() wake Run()
  std::uint16_t port_ = 0;
  Clock::duration period_{};
  std::atomic<bool> stop_{false};

  mutable std::mutex mutex_;
  Faults faults_;
  Stats stats_;
  bool streaming_ = false;
  sockaddr_in target_{};
  std::uint32_t remaining_ = 0;  // records left in a counted stream; 0 = unlimited
  std::uint32_t rdt_sequence_ = 0;
  std::uint32_t ft_sequence_ = 0;
  Clock::time_point next_due_{};
  bool stalled_ = false;  // a Service() pass saw Faults::stall while streaming; cleared on resume
  std::array<std::int32_t, 6> bias_{};
  std::optional<netft::RdtRecord> held_;
  std::vector<Delayed> delayed_;  // ring, sized at construction
  std::size_t delayed_head_ = 0;
  std::size_t delayed_size_ = 0;
  std::mt19937 rng_;
};

}  // namespace forcesync::emulation::devices
