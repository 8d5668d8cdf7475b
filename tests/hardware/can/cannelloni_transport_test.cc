// The cannelloni transport on UDP loopback (127.0.0.1 only): against a peer played by the test with
// hand-written datagrams, and two transports talking to each other.

#include "hardware/can/cannelloni_transport.h"

#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include <cerrno>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hardware/can/unique_fd.h"
#include "tests/hardware/can/can_test_util.h"
#include "tests/support/free_udp_port.h"

namespace forcesync::hardware::can {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

// A UDP socket on 127.0.0.1 that plays the far end of the tunnel.
class Peer {
 public:
  Peer() : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd_.get(), reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
    socklen_t length = sizeof address;
    ::getsockname(fd_.get(), reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
  }
  std::uint16_t port() const { return port_; }
  void SendTo(std::uint16_t port, const Bytes& bytes) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::sendto(fd_.get(), bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&to),
                       sizeof to),
              static_cast<ssize_t>(bytes.size()));
  }
  // The next datagram, waiting at most `timeout`; empty on timeout.
  Bytes Receive(std::chrono::milliseconds timeout = 5000ms) {
    pollfd p{fd_.get(), POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) != 1) return {};
    Bytes bytes(65536);
    const ssize_t n = ::recv(fd_.get(), bytes.data(), bytes.size(), 0);
    bytes.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return bytes;
  }

 private:
  UniqueFd fd_;
  std::uint16_t port_ = 0;
};

std::unique_ptr<CannelloniTransport> TransportTo(const Peer& peer, bool batch = false,
                                                 bool accept_any_source_port = false) {
  CannelloniTransport::Options options;
  options.host = "127.0.0.1";
  options.port = peer.port();
  options.local_port = 0;
  options.batch = batch;
  options.accept_any_source_port = accept_any_source_port;
  return std::make_unique<CannelloniTransport>(
      "cannelloni:127.0.0.1:" + std::to_string(peer.port()) + "?local=0", options);
}

// A UDP socket of another process on this machine, bound to `address` (a loopback address) on
// any free port: what a forger would send from.
UniqueFd SocketOn(const char* address) {
  UniqueFd fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  ::inet_pton(AF_INET, address, &a.sin_addr);
  EXPECT_EQ(::bind(fd.get(), reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << address;
  return fd;
}

sockaddr_in Loopback(std::uint16_t port) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return to;
}

// One datagram with one EMCY of node 1 (0x8611 following error): what ends a run.
const Bytes kForgedEmcy = {0x02, 0x00, 0x00, 0x00, 0x01,  //
                           0x00, 0x00, 0x00, 0x81, 0x08, 0x11, 0x86, 0x21, 0, 0, 0, 0, 0};

std::vector<CanFrame> ReceiveAll(CanTransport& t, std::chrono::milliseconds first = 5000ms) {
  std::vector<CanFrame> frames;
  CanFrame f;
  if (!t.Receive(&f, first)) return frames;
  frames.push_back(f);
  while (t.Receive(&f, 50ms)) frames.push_back(f);
  return frames;
}

TEST(CannelloniTransportTest, SendsOneDatagramPerFrameByDefault) {
  Peer peer;
  auto t = TransportTo(peer);
  EXPECT_NE(t->local_port(), 0);
  ASSERT_TRUE(t->Send(CanFrame::Standard(0x123, {0x11, 0x22})));
  EXPECT_EQ(peer.Receive(), (Bytes{0x02, 0x00, 0x00, 0x00, 0x01,  //
                                   0x00, 0x00, 0x01, 0x23, 0x02, 0x11, 0x22}));
  ASSERT_TRUE(t->Send(CanFrame::Remote(0x1ABCDEF, 3, true)));
  EXPECT_EQ(peer.Receive(), (Bytes{0x02, 0x00, 0x01, 0x00, 0x01,  // sequence 1
                                   0xC1, 0xAB, 0xCD, 0xEF, 0x03}));
  EXPECT_EQ(t->stats().frames_sent, 2u);
  EXPECT_EQ(t->tunnel_stats().datagrams_sent, 2u);
}

TEST(CannelloniTransportTest, BatchPacksUntilFlush) {
  Peer peer;
  auto t = TransportTo(peer, /*batch=*/true);
  ASSERT_TRUE(t->Send(CanFrame::Standard(0x080)));                // SYNC
  ASSERT_TRUE(t->Send(CanFrame::Standard(0x201, {0x01, 0x02})));  // an RPDO
  ASSERT_TRUE(t->Send(CanFrame::Standard(0x301, {0x0F})));
  EXPECT_EQ(t->queued_frames(), 3);
  EXPECT_TRUE(peer.Receive(100ms).empty());
  EXPECT_EQ(t->stats().frames_sent, 0u);  // not yet handed to the tunnel
  ASSERT_TRUE(t->Flush());
  EXPECT_EQ(peer.Receive(), (Bytes{0x02, 0x00, 0x00, 0x00, 0x03,              //
                                   0x00, 0x00, 0x00, 0x80, 0x00,              //
                                   0x00, 0x00, 0x02, 0x01, 0x02, 0x01, 0x02,  //
                                   0x00, 0x00, 0x03, 0x01, 0x01, 0x0F}));
  EXPECT_EQ(t->stats().frames_sent, 3u);
  EXPECT_TRUE(t->Flush());  // nothing queued
  // Receive() flushes first, so request/response code works without Flush().
  ASSERT_TRUE(t->Send(CanFrame::Standard(0x601, {0x40, 0x00, 0x10, 0x00})));
  CanFrame f;
  EXPECT_FALSE(t->Receive(&f, 0us));
  const Bytes request = peer.Receive();
  ASSERT_EQ(request.size(), 5u + 9u);
  EXPECT_EQ(request[2], 0x01);  // sequence 1
}

TEST(CannelloniTransportTest, FullDatagramGoesOutBySelf) {
  Peer peer;
  auto t = TransportTo(peer, /*batch=*/true);
  for (int i = 0; i < 113; ++i) {
    ASSERT_TRUE(t->Send(CanFrame::Extended(i, {1, 2, 3, 4, 5, 6, 7, 8})));
  }
  const Bytes first = peer.Receive();
  ASSERT_EQ(first.size(), 5u + 112u * 13u);
  EXPECT_EQ(first[3], 0x00);
  EXPECT_EQ(first[4], 112);
  EXPECT_EQ(t->queued_frames(), 1);
}

TEST(CannelloniTransportTest, ReceivesHandWrittenDatagrams) {
  Peer peer;
  auto t = TransportTo(peer);
  peer.SendTo(t->local_port(), {0x02, 0x00, 0x00, 0x00, 0x02,              //
                                0x00, 0x00, 0x01, 0x81, 0x02, 0xAA, 0xBB,  // 0x181
                                0x80, 0x00, 0x12, 0x34, 0x01, 0xCC});      // EFF 0x1234
  peer.SendTo(t->local_port(), {0x02, 0x00, 0x01, 0x00, 0x01,              //
                                0x20, 0x00, 0x00, 0x40, 0x08, 0, 0, 0, 0, 0, 0, 0, 0});  // bus-off
  const std::vector<CanFrame> frames = ReceiveAll(*t);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0], CanFrame::Standard(0x181, {0xAA, 0xBB}));
  EXPECT_EQ(frames[1], CanFrame::Extended(0x1234, {0xCC}));
  EXPECT_TRUE(frames[2].error);
  EXPECT_EQ(frames[2].id, 0x40u);
  EXPECT_EQ(t->stats().frames_received, 2u);
  EXPECT_EQ(t->stats().error_frames, 1u);
  EXPECT_EQ(t->stats().sequence_gaps, 0u);
  EXPECT_EQ(t->tunnel_stats().datagrams_received, 2u);
}

TEST(CannelloniTransportTest, CountsSequenceGapsLateArrivalsAndWrapAround) {
  Peer peer;
  auto t = TransportTo(peer);
  auto datagram = [](std::uint8_t sequence) {
    return Bytes{0x02, 0x00, sequence,
                 0x00, 0x01, 0x00,
                 0x00, 0x00, static_cast<std::uint8_t>(sequence & 0x7F),
                 0x00};
  };
  for (int s : {253, 254, 255, 0, 1, 5, 3, 6, 6}) peer.SendTo(t->local_port(), datagram(s));
  const std::vector<CanFrame> frames = ReceiveAll(*t);
  EXPECT_EQ(frames.size(), 9u);                          // nothing dropped for its number
  EXPECT_EQ(t->stats().sequence_gaps, 3u);               // 2, 3, 4 jumped over
  EXPECT_EQ(t->tunnel_stats().late_datagrams, 1u);       // 3
  EXPECT_EQ(t->tunnel_stats().duplicate_datagrams, 1u);  // the second 6
  EXPECT_EQ(t->stats().errors, 0u);
}

TEST(CannelloniTransportTest, MalformedDatagramsAreCountedNeverDelivered) {
  Peer peer;
  auto t = TransportTo(peer);
  const Bytes bad[] = {
      {},                                                            // empty datagram
      {0x02},                                                        // cut header
      {0x03, 0x00, 0x00, 0x00, 0x00},                                // version 3
      {0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x01},              // cut frame
      {0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x01, 0x23, 0x0F},  // length 15
  };
  for (const Bytes& b : bad) peer.SendTo(t->local_port(), b);
  // One CAN FD frame (skipped, counted), then a good frame in the same datagram.
  peer.SendTo(t->local_port(), {0x02, 0x00, 0x00, 0x00, 0x02,                    //
                                0x00, 0x00, 0x01, 0x00, 0x82, 0x00, 0x01, 0x02,  // FD, 2
                                0x00, 0x00, 0x01, 0x01, 0x01, 0x77});
  const std::vector<CanFrame> frames = ReceiveAll(*t);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], CanFrame::Standard(0x101, {0x77}));
  EXPECT_EQ(t->tunnel_stats().malformed_datagrams, 5u);
  EXPECT_EQ(t->tunnel_stats().fd_frames_skipped, 1u);
  EXPECT_EQ(t->stats().errors, 6u);
}

TEST(CannelloniTransportTest, TwoTransportsTalkBothWays) {
  // a binds any free port; b takes a port that was free a moment ago (retried if it is taken).
  std::unique_ptr<CannelloniTransport> a, b;
  for (int attempt = 0; attempt < 5 && !b; ++attempt) {
    const std::uint16_t b_port = forcesync::test::FreeUdpPort();
    CannelloniTransport::Options ao;
    ao.host = "127.0.0.1";
    ao.port = b_port;
    ao.local_port = 0;
    a = std::make_unique<CannelloniTransport>("cannelloni:a", ao);
    CannelloniTransport::Options bo;
    bo.host = "127.0.0.1";
    bo.port = a->local_port();
    bo.local_port = b_port;
    bo.batch = true;
    try {
      b = std::make_unique<CannelloniTransport>("cannelloni:b", bo);
    } catch (const CanError&) {
    }
  }
  ASSERT_TRUE(b);
  std::vector<CanFrame> frames;
  for (std::uint8_t n = 0; n <= 8; ++n) {
    CanFrame s = CanFrame::Standard(0x700u + n);
    CanFrame e = CanFrame::Extended(0x18DA0000u + n);
    s.dlc = e.dlc = n;
    for (std::uint8_t i = 0; i < n; ++i) s.data[i] = e.data[i] = static_cast<std::uint8_t>(i + n);
    frames.push_back(s);
    frames.push_back(e);
    frames.push_back(CanFrame::Remote(0x600u + n, n));
    frames.push_back(CanFrame::Remote(0x1000u + n, n, true));
  }
  for (const CanFrame& f : frames) ASSERT_TRUE(a->Send(f));  // one datagram each
  EXPECT_EQ(ReceiveAll(*b), frames);
  for (const CanFrame& f : frames) ASSERT_TRUE(b->Send(f));  // packed
  ASSERT_TRUE(b->Flush());
  EXPECT_EQ(ReceiveAll(*a), frames);
  EXPECT_EQ(a->tunnel_stats().datagrams_sent, frames.size());
  EXPECT_EQ(b->tunnel_stats().datagrams_sent, 1u);
  EXPECT_EQ(a->tunnel_stats().datagrams_received, 1u);
  EXPECT_EQ(b->stats().frames_received, frames.size());
  EXPECT_EQ(a->stats().sequence_gaps + b->stats().sequence_gaps, 0u);
}

TEST(CannelloniTransportTest, ADatagramFromAnotherPortOfThePeersAddressIsNotTaken) {
  Peer peer;
  auto t = TransportTo(peer);
  // Another socket on 127.0.0.1, the peer's address, sends a well-formed datagram to our port.
  // Connected to it, the forger is told by the kernel's ICMP "port unreachable" that no socket
  // took it: ours is connected to the peer's port and never sees it.
  const UniqueFd forger = SocketOn("127.0.0.1");
  const sockaddr_in ours = Loopback(t->local_port());
  ASSERT_EQ(::connect(forger.get(), reinterpret_cast<const sockaddr*>(&ours), sizeof ours), 0);
  ASSERT_EQ(::send(forger.get(), kForgedEmcy.data(), kForgedEmcy.size(), 0),
            static_cast<ssize_t>(kForgedEmcy.size()));
  CanFrame f;
  EXPECT_FALSE(t->Receive(&f, 200ms));
  EXPECT_EQ(t->stats().frames_received, 0u);
  EXPECT_EQ(t->tunnel_stats().datagrams_received, 0u);
  pollfd p{forger.get(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 2000), 1);
  char byte;
  EXPECT_EQ(::recv(forger.get(), &byte, 1, MSG_DONTWAIT), -1);
  EXPECT_EQ(errno, ECONNREFUSED) << "the kernel did not refuse the forged datagram";
  // The peer itself is heard as before.
  peer.SendTo(t->local_port(), kForgedEmcy);
  ASSERT_TRUE(t->Receive(&f, 5000ms));
  EXPECT_EQ(f.id, 0x081u);
  EXPECT_EQ(t->stats().frames_received, 1u);
}

TEST(CannelloniTransportTest, AcceptHostTakesAnyPortOfThePeersAddressAndCountsOtherAddresses) {
  Peer peer;
  auto t = TransportTo(peer, /*batch=*/false, /*accept_any_source_port=*/true);
  const sockaddr_in ours = Loopback(t->local_port());
  // 127.0.0.2 is another address of this machine's loopback: not the peer's.
  const UniqueFd stranger = SocketOn("127.0.0.2");
  ASSERT_EQ(::sendto(stranger.get(), kForgedEmcy.data(), kForgedEmcy.size(), 0,
                     reinterpret_cast<const sockaddr*>(&ours), sizeof ours),
            static_cast<ssize_t>(kForgedEmcy.size()));
  CanFrame f;
  EXPECT_FALSE(t->Receive(&f, 200ms));
  EXPECT_EQ(t->tunnel_stats().foreign_datagrams, 1u);
  EXPECT_EQ(t->stats().errors, 1u);
  // From the peer's address on another port: taken, as the gateway setups that need it expect.
  const UniqueFd other_port = SocketOn("127.0.0.1");
  ASSERT_EQ(::sendto(other_port.get(), kForgedEmcy.data(), kForgedEmcy.size(), 0,
                     reinterpret_cast<const sockaddr*>(&ours), sizeof ours),
            static_cast<ssize_t>(kForgedEmcy.size()));
  ASSERT_TRUE(t->Receive(&f, 5000ms));
  EXPECT_EQ(f.id, 0x081u);
  EXPECT_EQ(t->tunnel_stats().foreign_datagrams, 1u);
}

TEST(CannelloniTransportTest, ADatagramToAPeerThatIsNotListeningIsSentAgainOnce) {
  const std::uint16_t gone_port = forcesync::test::FreeUdpPort();  // nothing listens there
  CannelloniTransport::Options options;
  options.host = "127.0.0.1";
  options.port = gone_port;
  options.local_port = 0;
  CannelloniTransport t("cannelloni:127.0.0.1:" + std::to_string(gone_port) + "?local=0", options);
  EXPECT_TRUE(t.Send(CanFrame::Standard(0x080)));  // lands nowhere: ICMP port unreachable
  std::this_thread::sleep_for(50ms);
  // The connected socket reports the ICMP error at its next call; the datagram is sent again.
  EXPECT_TRUE(t.Send(CanFrame::Standard(0x080)));
  EXPECT_EQ(t.tunnel_stats().peer_unreachable, 1u);
  EXPECT_EQ(t.tunnel_stats().datagrams_sent, 2u);
}

TEST(CannelloniTransportTest, PortInUseIsNamed) {
  Peer peer;
  auto first = TransportTo(peer);
  CannelloniTransport::Options options;
  options.host = "127.0.0.1";
  options.port = peer.port();
  options.local_port = first->local_port();
  const std::string uri = "cannelloni:127.0.0.1:" + std::to_string(peer.port()) +
                          "?local=" + std::to_string(first->local_port());
  try {
    CannelloniTransport second(uri, options);
    FAIL() << "bound a port in use";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr(uri + ": cannot bind local UDP port " +
                          std::to_string(first->local_port()) + ": Address already in use"));
  }
}

}  // namespace
}  // namespace forcesync::hardware::can
