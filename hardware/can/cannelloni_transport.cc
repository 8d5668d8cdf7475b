#include "hardware/can/cannelloni_transport.h"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "hardware/can/fd_wait.h"

namespace forcesync::hardware::can {

CannelloniTransport::CannelloniTransport(std::string uri, const Options& options)
    : uri_(std::move(uri)), batch_(options.batch) {
  peer_.sin_family = AF_INET;
  peer_.sin_port = htons(options.port);
  if (::inet_pton(AF_INET, options.host.c_str(), &peer_.sin_addr) != 1) {
    throw std::invalid_argument(uri_ + ": host \"" + options.host +
                                "\" is not a numeric IPv4 address");
  }
  if (options.port == 0) throw std::invalid_argument(uri_ + ": the peer's port must be 1..65535");
  socket_.reset(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!socket_.valid()) {
    throw CanError(uri_ + ": socket(AF_INET, SOCK_DGRAM) failed: " + std::strerror(errno));
  }
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(options.local_port);
  const bool loopback = (ntohl(peer_.sin_addr.s_addr) >> 24) == 127;
  local.sin_addr.s_addr = htonl(loopback ? INADDR_LOOPBACK : INADDR_ANY);
  if (::bind(socket_.get(), reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const int error = errno;
    throw CanError(
        uri_ + ": cannot bind local UDP port " + std::to_string(options.local_port) + ": " +
        std::strerror(error) +
        (error == EADDRINUSE ? " (another program or tunnel uses it; choose ?local=)" : ""));
  }
  socklen_t length = sizeof local;
  ::getsockname(socket_.get(), reinterpret_cast<sockaddr*>(&local), &length);
  local_port_ = ntohs(local.sin_port);
  if (!options.accept_any_source_port) {
    // A connected UDP socket is given only the peer's datagrams: the kernel filters by address
    // and port before anything reaches us (and reports the peer's ICMP errors to us).
    if (::connect(socket_.get(), reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_) != 0) {
      throw CanError(uri_ + ": cannot connect the UDP socket to the peer: " + std::strerror(errno));
    }
    connected_ = true;
  }
  writer_.Begin(next_sequence_);
}

bool CannelloniTransport::Flush() {
  if (writer_.empty()) return true;
  const auto bytes = writer_.bytes();
  const std::uint16_t frames = writer_.frame_count();
  bool sent = false;
  bool refused_once = false;
  for (;;) {
    const ssize_t n = connected_
                          ? ::send(socket_.get(), bytes.data(), bytes.size(), 0)
                          : ::sendto(socket_.get(), bytes.data(), bytes.size(), 0,
                                     reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
    if (n == static_cast<ssize_t>(bytes.size())) {
      sent = true;
      break;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == ECONNREFUSED && !refused_once) {
      // The ICMP error of an earlier datagram (the peer was not listening then); this one may
      // arrive. Count it and send again, once.
      refused_once = true;
      ++tunnel_.peer_unreachable;
      ++stats_.errors;
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
      stats_.overruns += frames;
    } else {
      // ENETUNREACH and the like: the network may come back; the frames of this datagram are lost.
      ++stats_.errors;
      stats_.overruns += frames;
    }
    break;
  }
  if (sent) {
    stats_.frames_sent += frames;
    ++tunnel_.datagrams_sent;
    ++next_sequence_;  // the peer counts the datagrams it gets; one not sent is not a gap
  }
  writer_.Begin(next_sequence_);
  return sent;
}

bool CannelloniTransport::Send(const CanFrame& frame) {
  if (!frame.valid() || frame.error) {
    throw std::invalid_argument(uri_ + ": Send of an invalid frame " + ToString(frame));
  }
  if (!writer_.Add(frame)) {
    Flush();  // full: this datagram goes, the frame starts the next one
    writer_.Add(frame);
  }
  if (!batch_) return Flush();
  return true;
}

CannelloniTransport::Load CannelloniTransport::LoadDatagram() {
  // Bounded, so that a flood of bad datagrams cannot hold Receive() past its deadline.
  for (int i = 0; i < 64; ++i) {
    sockaddr_in source{};
    socklen_t source_length = sizeof source;
    const ssize_t n = ::recvfrom(socket_.get(), receive_buffer_.data(), receive_buffer_.size(),
                                 MSG_TRUNC, reinterpret_cast<sockaddr*>(&source), &source_length);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return Load::kEmpty;
      // ECONNREFUSED and the like (an ICMP error of an earlier send): not fatal for UDP.
      if (errno == ECONNREFUSED) ++tunnel_.peer_unreachable;
      ++stats_.errors;
      continue;
    }
    // accept=peer: the kernel delivers nothing else to a connected socket; checked all the same.
    if (source.sin_addr.s_addr != peer_.sin_addr.s_addr ||
        (connected_ && source.sin_port != peer_.sin_port)) {
      ++tunnel_.foreign_datagrams;
      ++stats_.errors;
      continue;
    }
    if (static_cast<std::size_t>(n) > receive_buffer_.size() ||
        reader_.Reset(receive_buffer_.data(), static_cast<std::size_t>(n)) !=
            cannelloni::DatagramReader::Status::kOk) {
      ++tunnel_.malformed_datagrams;
      ++stats_.errors;
      continue;
    }
    ++tunnel_.datagrams_received;
    tunnel_.fd_frames_skipped += reader_.fd_frames();
    stats_.errors += reader_.fd_frames();
    const auto gaps_before = tracker_.gaps();
    switch (tracker_.Observe(reader_.sequence())) {
      case cannelloni::SequenceTracker::Arrival::kLate:
        ++tunnel_.late_datagrams;
        break;
      case cannelloni::SequenceTracker::Arrival::kDuplicate:
        ++tunnel_.duplicate_datagrams;
        break;
      default:
        break;
    }
    stats_.sequence_gaps += tracker_.gaps() - gaps_before;
    if (reader_.frame_count() > reader_.fd_frames()) return Load::kLoaded;
  }
  return Load::kBusy;
}

bool CannelloniTransport::Receive(CanFrame* frame, std::chrono::microseconds timeout) {
  const auto deadline = DeadlineAfter(timeout);
  Flush();
  for (;;) {
    if (reader_.Next(frame)) {
      if (frame->error) {
        ++stats_.error_frames;
      } else {
        ++stats_.frames_received;
      }
      return true;
    }
    const Load load = LoadDatagram();
    if (load == Load::kLoaded) continue;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    if (load == Load::kEmpty) WaitForFd(socket_.get(), false, deadline);
  }
}

}  // namespace forcesync::hardware::can
