// NetFtClient against NetFtBoxEmulator on 127.0.0.1, the emulator served by its own thread (Run()),
// and the emulator against requests written out by hand.

#include "emulation/devices/netft_box_emulator.h"

#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "hardware/netft/netft_client.h"
#include "tests/support/counting_allocator.h"

namespace forcesync::emulation::devices {
namespace {

using hardware::netft::NetFtCalibration;
using hardware::netft::NetFtClient;
using hardware::netft::NetFtSample;
using hardware::netft::NetFtStatusSeverity;
using hardware::netft::NetFtWrench;
using ::testing::HasSubstr;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// An emulator serving in a thread for the lifetime of the object.
class ServedEmulator {
 public:
  explicit ServedEmulator(NetFtBoxEmulator::Options options,
                          NetFtBoxEmulator::WrenchSource source = ConstantWrench())
      : emulator_(std::move(options), std::move(source)), thread_([this] { emulator_.Run(); }) {}
  ~ServedEmulator() {
    emulator_.RequestStop();
    thread_.join();
  }
  NetFtBoxEmulator& operator*() { return emulator_; }
  NetFtBoxEmulator* operator->() { return &emulator_; }

  static NetFtBoxEmulator::WrenchSource ConstantWrench() {
    return [](Clock::time_point) { return NetFtWrench{{1.5, -2.0, 10.0}, {0.25, -0.125, 0.0}}; };
  }

 private:
  NetFtBoxEmulator emulator_;
  std::thread thread_;
};

NetFtBoxEmulator::Options EmulatorOptions() {
  NetFtBoxEmulator::Options o;
  o.port = 0;  // any free port on 127.0.0.1
  o.rate_hz = 1000.0;
  return o;
}

NetFtClient::Options ClientOptions(std::uint16_t port) {
  NetFtClient::Options o;
  o.host = "127.0.0.1";
  o.port = port;
  return o;
}

// Polls until `done()` or `timeout`; false on timeout.
template <typename Done>
bool PollUntil(NetFtClient& client, Done done, std::chrono::milliseconds timeout = 10000ms) {
  const auto deadline = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() >= deadline) return false;
    client.Poll(50ms);
  }
  return true;
}

// Waits until the emulator has produced all `count` records of a counted stream and stopped
// (at most 20 s), then drains the client until quiet. (Waiting on `streaming` alone is a race:
// before the box thread has read the start request it is not streaming yet, and the drain would
// then end at the first 100 ms the box thread is descheduled.)
void FinishCountedStream(ServedEmulator& box, NetFtClient& client, std::uint32_t count) {
  const auto deadline = Clock::now() + 20s;
  for (;;) {
    const NetFtBoxEmulator::Stats s = box->stats();
    if ((s.rdt_sequence == count && !s.streaming) || Clock::now() >= deadline) break;
    client.Poll(50ms);
  }
  while (client.Poll(100ms)) {
  }
}

TEST(NetFtBoxEmulatorTest, StreamsTheSourceWrench) {
  ServedEmulator box(EmulatorOptions());
  NetFtClient client(ClientOptions(box->port()));
  client.StartStreaming();
  ASSERT_TRUE(PollUntil(client, [&] { return client.has_sample(); }));
  const NetFtWrench& w = client.latest().wrench;
  EXPECT_NEAR(w.force_N[0], 1.5, 1e-6);
  EXPECT_NEAR(w.force_N[1], -2.0, 1e-6);
  EXPECT_NEAR(w.force_N[2], 10.0, 1e-6);
  EXPECT_NEAR(w.torque_Nm[0], 0.25, 1e-6);
  EXPECT_NEAR(w.torque_Nm[1], -0.125, 1e-6);
  EXPECT_EQ(client.latest().status, 0u);
  ASSERT_TRUE(PollUntil(client, [&] { return client.latest().rdt_sequence >= 50; }));
  EXPECT_EQ(client.stats().records_lost, 0u);
  EXPECT_EQ(client.stats().records_out_of_order, 0u);
  client.StopStreaming();
  ASSERT_TRUE(PollUntil(client, [&] { return !box->stats().streaming; }));
  while (client.Poll(100ms)) {
  }
  const std::uint32_t last = client.latest().rdt_sequence;
  EXPECT_FALSE(client.Poll(100ms));  // stopped: nothing more
  EXPECT_EQ(client.latest().rdt_sequence, last);
  EXPECT_EQ(box->stats().start_requests, 1u);
  EXPECT_EQ(box->stats().stop_requests, 1u);
}

TEST(NetFtBoxEmulatorTest, CountedStreamSendsExactlyThatMany) {
  ServedEmulator box(EmulatorOptions());
  NetFtClient client(ClientOptions(box->port()));
  client.StartStreaming(200);
  FinishCountedStream(box, client, 200);
  EXPECT_EQ(box->stats().records_sent, 200u);
  EXPECT_EQ(client.latest().rdt_sequence, 200u);
  EXPECT_EQ(client.stats().records_received, 200u);
}

TEST(NetFtBoxEmulatorTest, SoftwareBiasZeroesTheReading) {
  ServedEmulator box(EmulatorOptions());
  NetFtClient client(ClientOptions(box->port()));
  client.StartStreaming();
  ASSERT_TRUE(PollUntil(client, [&] { return client.has_sample(); }));
  client.SetSoftwareBias();
  ASSERT_TRUE(PollUntil(client, [&] {
    const NetFtWrench& w = client.latest().wrench;
    return w.force_N[2] == 0.0 && w.force_N[0] == 0.0 && w.torque_Nm[0] == 0.0;
  }));
  EXPECT_EQ(box->stats().bias_requests, 1u);
}

TEST(NetFtBoxEmulatorTest, DroppedRecordsAreSeenAsLost) {
  ServedEmulator box(EmulatorOptions());
  NetFtBoxEmulator::Faults faults;
  faults.drop_fraction = 0.1;
  box->SetFaults(faults);
  NetFtClient client(ClientOptions(box->port()));
  const std::uint32_t n = 2000;
  client.StartStreaming(n);
  FinishCountedStream(box, client, n);
  const auto stats = box->stats();
  EXPECT_EQ(stats.records_sent + stats.records_dropped, n);
  // 10 % of 2000 (binomial: sd 13.4; the seed is fixed, so this is one exact number anyway).
  EXPECT_NEAR(static_cast<double>(stats.records_dropped), 200.0, 80.0);
  const std::uint32_t last = client.latest().rdt_sequence;
  EXPECT_EQ(client.stats().records_received + client.stats().records_lost, last);
  EXPECT_EQ(client.stats().records_out_of_order, 0u);
  // Every dropped record is a gap the client saw, except those after the last one it received.
  // (Exactly so unless the kernel also dropped some, which only a test thread stalled for a large
  // part of the socket buffer — about 200 records — would cause; then the client saw more gaps.)
  EXPECT_LE(client.stats().records_received, stats.records_sent);
  if (client.stats().records_received == stats.records_sent) {
    EXPECT_EQ(client.stats().records_lost, stats.records_dropped - (n - last));
  } else {
    EXPECT_GT(client.stats().records_lost, stats.records_dropped - (n - last));
  }
}

TEST(NetFtBoxEmulatorTest, ReorderedRecordsAreSeenOutOfOrder) {
  ServedEmulator box(EmulatorOptions());
  NetFtBoxEmulator::Faults faults;
  faults.reorder_fraction = 0.2;
  box->SetFaults(faults);
  NetFtClient client(ClientOptions(box->port()));
  client.StartStreaming(1000);
  FinishCountedStream(box, client, 1000);
  const auto stats = box->stats();
  EXPECT_EQ(stats.records_sent, 1000u);
  EXPECT_GT(stats.records_reordered, 100u);
  // Each held-back record k arrives after k+1: k+1 looks like a gap of one, k comes late. (If the
  // kernel dropped some — see DroppedRecordsAreSeenAsLost — fewer late ones arrive.)
  EXPECT_EQ(client.stats().records_lost, stats.records_reordered);
  if (client.stats().records_received == stats.records_sent) {
    EXPECT_EQ(client.stats().records_out_of_order, stats.records_reordered);
    EXPECT_EQ(client.latest().rdt_sequence, 1000u);
  } else {
    EXPECT_LT(client.stats().records_out_of_order, stats.records_reordered);
  }
}

TEST(NetFtBoxEmulatorTest, StalledBoxSendsNothingAndTheSampleAges) {
  ServedEmulator box(EmulatorOptions());
  NetFtClient client(ClientOptions(box->port()));
  client.StartStreaming();
  ASSERT_TRUE(PollUntil(client, [&] { return client.latest().rdt_sequence >= 10; }));
  NetFtBoxEmulator::Faults faults;
  faults.stall = true;
  box->SetFaults(faults);
  // Records already on their way arrive; then silence.
  while (client.Poll(100ms)) {
  }
  const NetFtSample frozen = client.latest();
  const auto quiet_start = Clock::now();
  EXPECT_FALSE(client.Poll(200ms));
  EXPECT_GE(frozen.age(Clock::now()), Clock::now() - quiet_start);
  EXPECT_GE(frozen.age(Clock::now()), 200ms);
  faults.stall = false;
  box->SetFaults(faults);
  ASSERT_TRUE(
      PollUntil(client, [&] { return client.latest().rdt_sequence > frozen.rdt_sequence; }));
  EXPECT_EQ(client.stats().records_lost, 0u);  // a stall is silence, not loss
}

// A stall seen by one Service() pass and cleared before the next (the rig emulator's loop may
// sleep through a stall when nothing else is due): the stream resumes fresh, one record due at
// the pass that sees it cleared — not a burst of the frozen period's records, and no slip.
// Simulated time, both sides in this thread.
TEST(NetFtBoxEmulatorTest, StallResumesFreshWithoutABurst) {
  NetFtBoxEmulator box(EmulatorOptions(), ServedEmulator::ConstantWrench());
  NetFtClient client(ClientOptions(box.port()));
  client.StartStreaming();
  Clock::time_point t = Clock::now();
  for (int i = 0; i < 10; ++i, t += 1ms) {
    box.Service(t);
    client.Poll(0us);
  }
  ASSERT_EQ(box.stats().records_sent, 10u);
  NetFtBoxEmulator::Faults faults;
  faults.stall = true;
  box.SetFaults(faults);
  box.Service(t);  // the pass that applies it: nothing
  EXPECT_EQ(box.stats().records_sent, 10u);
  faults.stall = false;
  box.SetFaults(faults);
  t += 500ms;
  box.Service(t);  // the pass that clears it: one record, due now
  EXPECT_EQ(box.stats().records_sent, 11u);
  EXPECT_EQ(box.stats().rdt_sequence, 11u);  // nothing numbered while frozen
  EXPECT_EQ(box.stats().schedule_slips, 0u);
  EXPECT_EQ(box.next_deadline(), t + 1ms);  // and on from there at the rate
  ASSERT_TRUE(client.Poll(1000ms));
  EXPECT_EQ(client.latest().rdt_sequence, 11u);
  EXPECT_EQ(client.stats().records_lost, 0u);
}

TEST(NetFtBoxEmulatorTest, SaturationSetsStatusAndClamps) {
  NetFtBoxEmulator::Options options = EmulatorOptions();
  options.range = {{40.0, 40.0, 120.0}, {2.0, 2.0, 2.0}};
  ServedEmulator box(options, [](Clock::time_point) {
    return NetFtWrench{{10.0, 0.0, 500.0}, {0.0, 0.0, 0.0}};  // Fz over its 120 N range
  });
  NetFtClient client(ClientOptions(box->port()));
  client.StartStreaming();
  ASSERT_TRUE(PollUntil(client, [&] { return client.has_sample(); }));
  EXPECT_EQ(client.latest().status, 0x80020000u);
  EXPECT_NEAR(client.latest().wrench.force_N[2], 120.0, 1e-6);
  EXPECT_NEAR(client.latest().wrench.force_N[0], 10.0, 1e-6);
  EXPECT_EQ(client.latest().severity(), NetFtStatusSeverity::kError);
}

TEST(NetFtBoxEmulatorTest, SaturateFaultFlagsEveryRecord) {
  ServedEmulator box(EmulatorOptions());
  NetFtBoxEmulator::Faults faults;
  faults.saturate = true;
  box->SetFaults(faults);
  NetFtClient client(ClientOptions(box->port()));
  client.StartStreaming(50);
  FinishCountedStream(box, client, 50);
  EXPECT_EQ(client.stats().status_flagged_records, client.stats().records_received);
  EXPECT_EQ(client.latest().status, 0x80020000u);
  EXPECT_NEAR(client.latest().wrench.force_N[2], 10.0, 1e-6);  // within range: value unchanged
}

TEST(NetFtBoxEmulatorTest, LatencyDelaysEveryRecord) {
  ServedEmulator box(EmulatorOptions());
  NetFtBoxEmulator::Faults faults;
  faults.latency = 80ms;
  box->SetFaults(faults);
  NetFtClient client(ClientOptions(box->port()));
  const auto start = Clock::now();
  client.StartStreaming();
  ASSERT_TRUE(PollUntil(client, [&] { return client.has_sample(); }));
  // The first record is due at once and leaves 80 ms later: a lower bound only (a loaded machine
  // may add to it, never take away).
  EXPECT_GE(client.latest().received_at - start, 80ms);
  ASSERT_TRUE(PollUntil(client, [&] { return client.latest().rdt_sequence >= 20; }));
  EXPECT_EQ(client.stats().records_lost, 0u);
}

TEST(NetFtBoxEmulatorTest, ServiceAndPollAllocateNothing) {
  // Both sides in this thread: Service() at a simulated 1 kHz, the client polling after each.
  NetFtBoxEmulator::Options options = EmulatorOptions();
  NetFtBoxEmulator box(options, ServedEmulator::ConstantWrench());
  NetFtBoxEmulator::Faults faults;
  faults.drop_fraction = 0.05;
  faults.reorder_fraction = 0.05;
  faults.latency = 3ms;
  box.SetFaults(faults);
  NetFtClient client(ClientOptions(box.port()));
  client.StartStreaming();
  Clock::time_point t = Clock::now();
  auto run = [&](int ticks) {
    for (int i = 0; i < ticks; ++i) {
      t += 1ms;
      box.Service(t);
      client.Poll(0us);
    }
  };
  run(20);  // the start request is handled, records flow
  long allocations = 0;
  {
    forcesync::test::AllocationCounter counter;
    run(1000);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(client.stats().records_received, 500u);
}

TEST(NetFtBoxEmulatorTest, IgnoresBadRequests) {
  ServedEmulator box(EmulatorOptions());
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(box->port());
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const std::uint8_t bad[][8] = {
      {0x43, 0x21, 0x00, 0x02, 0, 0, 0, 0},  // wrong header
      {0x12, 0x34, 0x00, 0x03, 0, 0, 0, 0},  // buffered streaming: not emulated
      {0x12, 0x34, 0x00, 0x99, 0, 0, 0, 0},  // unknown command
  };
  for (const auto& b : bad) {
    ::sendto(fd, b, sizeof b, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  }
  ::sendto(fd, bad[0], 5, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);  // short
  // A good start request for 3 records, by hand, from the same socket.
  const std::uint8_t start[8] = {0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x00, 0x03};
  ::sendto(fd, start, sizeof start, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  int records = 0;
  std::uint8_t buffer[64];
  pollfd p{fd, POLLIN, 0};
  while (records < 3 && ::poll(&p, 1, 5000) == 1) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    ASSERT_EQ(n, 36);
    ++records;
    EXPECT_EQ(buffer[3], records);  // rdt_sequence 1, 2, 3 (big-endian, low byte last)
  }
  ::close(fd);
  EXPECT_EQ(records, 3);
  EXPECT_EQ(box->stats().bad_requests, 4u);
}

TEST(NetFtBoxEmulatorTest, OptionsAndFaultsAreValidated) {
  auto source = ServedEmulator::ConstantWrench();
  NetFtBoxEmulator::Options o = EmulatorOptions();
  o.rate_hz = 0.0;
  try {
    NetFtBoxEmulator e(o, source);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("rate_hz = 0.000000; allowed: (0, 10000]"));
  }
  o = EmulatorOptions();
  o.bind_host = "localhost";
  EXPECT_THROW(NetFtBoxEmulator(o, source), std::invalid_argument);
  o = EmulatorOptions();
  o.range.torque_Nm[2] = 0.0;
  EXPECT_THROW(NetFtBoxEmulator(o, source), std::invalid_argument);
  NetFtBoxEmulator e(EmulatorOptions(), source);
  NetFtBoxEmulator::Faults f;
  f.drop_fraction = 1.5;
  try {
    e.SetFaults(f);
    FAIL();
  } catch (const std::invalid_argument& x) {
    EXPECT_THAT(x.what(), HasSubstr("drop_fraction = 1.500000; allowed: [0, 1]"));
  }
  f = {};
  f.latency = 2s;
  EXPECT_THROW(e.SetFaults(f), std::invalid_argument);
  // The port is taken: a second emulator on it cannot bind.
  NetFtBoxEmulator::Options same = EmulatorOptions();
  same.port = e.port();
  try {
    NetFtBoxEmulator twin(same, source);
    FAIL();
  } catch (const std::runtime_error& x) {
    EXPECT_THAT(x.what(), HasSubstr("cannot bind UDP 127.0.0.1:" + std::to_string(e.port())));
  }
}

}  // namespace
}  // namespace forcesync::emulation::devices
