// NetFtClient against a box played by the test: a UDP socket on 127.0.0.1 that reads the
// client's request bytes and answers with hand-written 36-byte records.

#include "hardware/netft/netft_client.h"

#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <vector>

#include "tests/support/counting_allocator.h"

namespace forcesync::hardware::netft {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

// Big-endian record bytes, spelled out field by field.
Bytes Record(std::uint32_t rdt, std::uint32_t ft, std::uint32_t status,
             std::array<std::int32_t, 6> counts) {
  Bytes b;
  auto put = [&b](std::uint32_t v) {
    b.push_back(static_cast<std::uint8_t>(v >> 24));
    b.push_back(static_cast<std::uint8_t>(v >> 16));
    b.push_back(static_cast<std::uint8_t>(v >> 8));
    b.push_back(static_cast<std::uint8_t>(v));
  };
  put(rdt);
  put(ft);
  put(status);
  for (std::int32_t c : counts) put(static_cast<std::uint32_t>(c));
  return b;
}

class FakeBox {
 public:
  FakeBox() : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    socklen_t length = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &length);
    port_ = ntohs(a.sin_port);
  }
  ~FakeBox() { ::close(fd_); }
  std::uint16_t port() const { return port_; }
  // The next request's bytes (remembering who sent it); empty after 5 s.
  Bytes ReadRequest() {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 5000) != 1) return {};
    Bytes b(64);
    socklen_t length = sizeof client_;
    const ssize_t n =
        ::recvfrom(fd_, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&client_), &length);
    b.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return b;
  }
  void Send(const Bytes& b) {
    ASSERT_EQ(
        ::sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&client_), sizeof client_),
        static_cast<ssize_t>(b.size()));
  }

 private:
  int fd_;
  std::uint16_t port_ = 0;
  sockaddr_in client_{};
};

NetFtClient::Options OptionsFor(const FakeBox& box, NetFtCalibration calibration = {}) {
  NetFtClient::Options o;
  o.host = "127.0.0.1";
  o.port = box.port();
  o.calibration = calibration;
  return o;
}

// Sends `records`, then polls until the client has seen the last one's sequence (or 5 s).
void Deliver(FakeBox& box, NetFtClient& client, const std::vector<Bytes>& records,
             std::uint32_t last_rdt) {
  for (const Bytes& r : records) box.Send(r);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < deadline) {
    client.Poll(100ms);
    if (client.has_sample() && client.latest().rdt_sequence == last_rdt) {
      client.Poll(20ms);  // and whatever else was sent behind it
      return;
    }
  }
  ADD_FAILURE() << "record " << last_rdt << " never became the newest";
}

TEST(NetFtClientTest, RequestBytes) {
  FakeBox box;
  NetFtClient client(OptionsFor(box));
  EXPECT_EQ(client.endpoint(), "127.0.0.1:" + std::to_string(box.port()));
  client.StartStreaming();
  EXPECT_EQ(box.ReadRequest(), (Bytes{0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00}));
  client.StartStreaming(500);
  EXPECT_EQ(box.ReadRequest(), (Bytes{0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x01, 0xF4}));
  client.SetSoftwareBias();
  EXPECT_EQ(box.ReadRequest(), (Bytes{0x12, 0x34, 0x00, 0x42, 0x00, 0x00, 0x00, 0x00}));
  client.StopStreaming();
  EXPECT_EQ(box.ReadRequest(), (Bytes{0x12, 0x34, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(client.stats().requests_sent, 4u);
}

TEST(NetFtClientTest, DecodesARecordWithTheCalibration) {
  FakeBox box;
  NetFtClient client(OptionsFor(box, NetFtCalibration(1000000.0, 500000.0)));
  EXPECT_FALSE(client.has_sample());
  client.StartStreaming();
  ASSERT_FALSE(box.ReadRequest().empty());
  const auto before = std::chrono::steady_clock::now();
  box.Send({0x00, 0x00, 0x00, 0x07, 0x00, 0x00, 0x10, 0x00, 0x00, 0x00, 0x00, 0x00,  //
            0x00, 0x1E, 0x84, 0x80,    // Fx 2000000 → 2 N
            0xFF, 0xF8, 0x5E, 0xE0,    // Fy -500000 → -0.5 N
            0x00, 0x00, 0x00, 0x01,    // Fz 1 → 1e-6 N
            0x00, 0x07, 0xA1, 0x20,    // Tx 500000 → 1 N·m
            0x00, 0x00, 0x00, 0x00,    //
            0xFF, 0xFF, 0xFF, 0xFF});  // Tz -1 → -2e-6 N·m
  ASSERT_TRUE(client.Poll(5s));
  const auto after = std::chrono::steady_clock::now();
  const NetFtSample& s = client.latest();
  EXPECT_TRUE(client.has_sample());
  EXPECT_EQ(s.rdt_sequence, 7u);
  EXPECT_EQ(s.ft_sequence, 4096u);
  EXPECT_EQ(s.status, 0u);
  EXPECT_EQ(s.severity(), NetFtStatusSeverity::kOk);
  EXPECT_DOUBLE_EQ(s.wrench.force_N[0], 2.0);
  EXPECT_DOUBLE_EQ(s.wrench.force_N[1], -0.5);
  EXPECT_DOUBLE_EQ(s.wrench.force_N[2], 1e-6);
  EXPECT_DOUBLE_EQ(s.wrench.torque_Nm[0], 1.0);
  EXPECT_DOUBLE_EQ(s.wrench.torque_Nm[1], 0.0);
  EXPECT_DOUBLE_EQ(s.wrench.torque_Nm[2], -2e-6);
  EXPECT_GE(s.received_at, before);
  EXPECT_LE(s.received_at, after);
  EXPECT_EQ(s.age(s.received_at + 3ms), 3ms);
}

TEST(NetFtClientTest, KeepsTheNewestOfAllWaitingRecords) {
  FakeBox box;
  NetFtClient client(OptionsFor(box));
  client.StartStreaming();
  ASSERT_FALSE(box.ReadRequest().empty());
  for (std::uint32_t i = 1; i <= 50; ++i)
    box.Send(Record(i, i, 0, {static_cast<int>(i), 0, 0, 0, 0, 0}));
  // Let them all arrive, then one Poll() drains them.
  Deliver(box, client, {Record(51, 51, 0, {51, 0, 0, 0, 0, 0})}, 51);
  EXPECT_EQ(client.latest().counts[0], 51);
  EXPECT_EQ(client.stats().records_received, 51u);
  EXPECT_EQ(client.stats().records_lost, 0u);
  EXPECT_EQ(client.stats().records_out_of_order, 0u);
  EXPECT_FALSE(client.Poll(0us));  // nothing newer
}

TEST(NetFtClientTest, CountsLostAndOutOfOrderAcrossTheWrap) {
  FakeBox box;
  NetFtClient client(OptionsFor(box));
  client.StartStreaming();
  ASSERT_FALSE(box.ReadRequest().empty());
  Deliver(box, client,
          {Record(0xFFFFFFFD, 1, 0, {}), Record(0xFFFFFFFE, 2, 0, {}), Record(0xFFFFFFFF, 3, 0, {}),
           Record(0x00000000, 4, 0, {}), Record(0x00000003, 7, 0, {}),  // 1, 2 lost
           Record(0x00000002, 6, 0, {}),                                // late: out of order
           Record(0x00000003, 7, 0, {}),                                // twice: out of order
           Record(0x00000004, 8, 0, {})},
          4);
  EXPECT_EQ(client.latest().rdt_sequence, 4u);
  EXPECT_EQ(client.latest().ft_sequence, 8u);
  EXPECT_EQ(client.stats().records_received, 8u);
  EXPECT_EQ(client.stats().records_lost, 2u);
  EXPECT_EQ(client.stats().records_out_of_order, 2u);
}

TEST(NetFtClientTest, NewStreamResetsTheReference) {
  FakeBox box;
  NetFtClient client(OptionsFor(box));
  client.StartStreaming();
  ASSERT_FALSE(box.ReadRequest().empty());
  Deliver(box, client, {Record(1000, 1, 0, {})}, 1000);
  client.StartStreaming();  // the box starts counting at 1 again
  ASSERT_FALSE(box.ReadRequest().empty());
  Deliver(box, client, {Record(1, 2, 0, {}), Record(2, 3, 0, {})}, 2);
  EXPECT_EQ(client.stats().records_out_of_order, 0u);
  EXPECT_EQ(client.stats().records_lost, 0u);
}

TEST(NetFtClientTest, MalformedDatagramsAreCountedNotDelivered) {
  FakeBox box;
  NetFtClient client(OptionsFor(box));
  client.StartStreaming();
  ASSERT_FALSE(box.ReadRequest().empty());
  Bytes record = Record(5, 5, 0, {1, 2, 3, 4, 5, 6});
  Bytes longer = record;
  longer.push_back(0);
  Bytes shorter(record.begin(), record.end() - 1);
  Bytes two = record;
  two.insert(two.end(), record.begin(), record.end());
  Deliver(box, client, {Bytes{}, shorter, longer, two, Bytes(1000, 0xFF), Record(6, 6, 0, {})}, 6);
  EXPECT_EQ(client.stats().malformed_datagrams, 5u);
  EXPECT_EQ(client.stats().records_received, 1u);
  EXPECT_EQ(client.latest().counts, (std::array<std::int32_t, 6>{}));
}

TEST(NetFtClientTest, SurfacesTheStatusWord) {
  FakeBox box;
  NetFtClient client(OptionsFor(box));
  client.StartStreaming();
  ASSERT_FALSE(box.ReadRequest().empty());
  Deliver(box, client, {Record(1, 1, 0x80020000, {})}, 1);
  EXPECT_EQ(client.latest().status, 0x80020000u);
  EXPECT_EQ(client.latest().severity(), NetFtStatusSeverity::kError);
  EXPECT_EQ(DescribeNetFtStatus(client.latest().status),
            "error summary, transducer saturation or A/D error");
  Deliver(box, client, {Record(2, 2, 0x80010000, {})}, 2);
  EXPECT_EQ(client.latest().severity(), NetFtStatusSeverity::kMonitorCondition);
  EXPECT_EQ(client.stats().status_flagged_records, 2u);
}

TEST(NetFtClientTest, OnlyTheBoxIsHeard) {
  FakeBox box;
  NetFtClient client(OptionsFor(box));
  client.StartStreaming();
  ASSERT_FALSE(box.ReadRequest().empty());
  // Records sent straight to the client's port from another port of the box's own address
  // (127.0.0.1) and from another address of this machine (127.0.0.2, loopback too).
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(client.local_port());
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const Bytes r = Record(99, 99, 0, {});
  for (const char* from : {"127.0.0.1", "127.0.0.2"}) {
    SCOPED_TRACE(from);
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    ::inet_pton(AF_INET, from, &a.sin_addr);
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    ASSERT_EQ(::sendto(fd, r.data(), r.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to), 36);
    ::close(fd);
  }
  EXPECT_FALSE(client.Poll(100ms));
  EXPECT_EQ(client.stats().records_received, 0u);
  EXPECT_EQ(client.stats().malformed_datagrams, 0u);
  // The box itself is heard.
  box.Send(Record(1, 1, 0, {}));
  EXPECT_TRUE(client.Poll(2000ms));
  EXPECT_EQ(client.latest().rdt_sequence, 1u);
}

TEST(NetFtClientTest, NothingListeningIsCountedNotFatal) {
  std::uint16_t port;
  {
    FakeBox gone;
    port = gone.port();
  }
  NetFtClient::Options o;
  o.host = "127.0.0.1";
  o.port = port;
  NetFtClient client(o);
  client.StartStreaming();
  EXPECT_FALSE(client.Poll(100ms));
  EXPECT_GE(client.stats().socket_errors, 1u);  // ICMP port unreachable on loopback
}

TEST(NetFtClientTest, BadOptionsAreRefusedNamingThem) {
  NetFtClient::Options o;
  o.host = "ft-sensor.local";
  try {
    NetFtClient client(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("\"ft-sensor.local\" is not a numeric IPv4 address"));
  }
  o.host = "127.0.0.1";
  o.port = 0;
  EXPECT_THROW(NetFtClient client(o), std::invalid_argument);
}

TEST(NetFtClientTest, PollAllocatesNothing) {
  FakeBox box;
  NetFtClient client(OptionsFor(box));
  client.StartStreaming();
  ASSERT_FALSE(box.ReadRequest().empty());
  std::vector<Bytes> records;
  for (std::uint32_t i = 1; i <= 200; ++i) records.push_back(Record(i, i, 0, {1, 2, 3, 4, 5, 6}));
  for (const Bytes& r : records) box.Send(r);
  long allocations = 0;
  std::uint32_t newest = 0;
  {
    forcesync::test::AllocationCounter counter;
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (newest < 200 && std::chrono::steady_clock::now() < deadline) {
      if (client.Poll(100ms)) newest = client.latest().rdt_sequence;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(newest, 200u);
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace forcesync::hardware::netft
