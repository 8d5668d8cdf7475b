#pragma once

#include <netinet/in.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "hardware/can/can_transport.h"
#include "hardware/can/cannelloni_datagram_reader.h"
#include "hardware/can/cannelloni_datagram_writer.h"
#include "hardware/can/cannelloni_format.h"
#include "hardware/can/cannelloni_sequence_tracker.h"
#include "hardware/can/unique_fd.h"

namespace forcesync::hardware::can {

/// Counters of the tunnel itself, beside CanTransportStats.
struct CannelloniTunnelStats {
  std::uint64_t datagrams_sent = 0;
  std::uint64_t datagrams_received = 0;   ///< well-formed, from the peer
  std::uint64_t late_datagrams = 0;       ///< overtaken by a newer one (delivered all the same)
  std::uint64_t duplicate_datagrams = 0;  ///< a sequence number seen twice in one lap (delivered)
  std::uint64_t malformed_datagrams = 0;  ///< refused whole (also in CanTransportStats::errors)
  /// accept=host only: from another IP address than the peer's (dropped). With accept=peer the
  /// kernel drops what does not come from HOST:PORT before it reaches us, so nothing is counted.
  std::uint64_t foreign_datagrams = 0;
  std::uint64_t fd_frames_skipped = 0;  ///< CAN FD frames (not representable; also in errors)
  /// ICMP "port unreachable" reported on the socket: nothing listened at the peer when an earlier
  /// datagram arrived there (also in errors).
  std::uint64_t peer_unreachable = 0;
};

/// The cannelloni CAN-over-UDP tunnel (protocol version 2, see cannelloni_format.h), to reach a
/// SocketCAN bus on another machine that runs `cannelloni -I can0 -R <our address> -r <local port>
/// -l <port>`: "cannelloni:HOST:PORT[?local=L][&batch=on|off][&accept=peer|host]".
///
/// UDP from local port L (default: PORT, as cannelloni's symmetric defaults expect; 0: any free
/// port, see local_port()) to HOST:PORT. The socket is bound to 127.0.0.1 when HOST is a loopback
/// address, otherwise to all interfaces.
///
/// Who is heard. accept=peer (the default): the socket is connected to HOST:PORT, so the kernel
/// hands us only datagrams from that address and port (cannelloni sends from the port it listens
/// on, -l): another process, even on this machine, cannot inject a frame — one forged EMCY would
/// end a run. accept=host: datagrams from HOST on any source port, as cannelloni itself accepts,
/// for a gateway whose datagrams arrive from another port than the one we send to (a NAT or port
/// forwarding that rewrites the source port, a gateway that sends from a socket of its own);
/// datagrams from other addresses are then dropped and counted (foreign_datagrams, errors).
///
/// Sending. batch=off (default): every Send() is one datagram, at once — what code written against
/// CanTransport alone expects (it may poll fd() for the reply to a request it just sent).
/// batch=on: Send() packs frames into the current datagram, which goes out when it is full
/// (kMaxSendDatagram = 1472 bytes, 112 eight-byte frames), on Flush(), or when Receive() is
/// called; a 1 kHz master sends SYNC and its RPDOs, then calls Flush() once: one datagram per
/// tick. There is no timer: a send window would need a clock the transport does not own, and a
/// real-time caller knows better than a timer when its tick's frames are complete. Send() never
/// blocks; a datagram the socket refuses (EAGAIN/ENOBUFS) loses its frames, counted in overruns,
/// and frames_sent counts the frames of the datagrams the socket took. Other send errors count in
/// errors (Send()/Flush() return false; a tunnel's network may come back).
///
/// Receiving. Each datagram is checked whole (DatagramReader) before any of its frames is
/// delivered: malformed ones are dropped and counted (errors, malformed_datagrams), CAN FD frames
/// skipped and counted (errors, fd_frames_skipped), error frames delivered with error = true
/// (error_frames). Sequence numbers (SequenceTracker) give stats().sequence_gaps (datagrams jumped
/// over) and late/duplicate counts; no datagram is dropped for its number. A datagram brings
/// several frames: after fd() polls readable, Receive(…, 0us) until false. Nothing allocates once
/// open.
class CannelloniTransport final : public CanTransport {
 public:
  struct Options {
    std::string host;                  ///< numeric IPv4 address of the peer
    std::uint16_t port = 20000;        ///< the peer's UDP port, > 0
    std::uint16_t local_port = 20000;  ///< ours; 0 = any free port
    bool batch = false;
    /// accept=host: take datagrams from `host` on any source port (see the class comment).
    bool accept_any_source_port = false;
  };

  /// Opens the socket. Throws CanError naming `uri` (bind failure, e.g. the port in use) or
  /// std::invalid_argument (host not numeric IPv4, port 0).
  CannelloniTransport(std::string uri, const Options& options);

  bool Send(const CanFrame& frame) override;
  bool Receive(CanFrame* frame, std::chrono::microseconds timeout) override;
  bool Flush() override;
  int fd() const override { return socket_.get(); }
  const CanTransportStats& stats() const override { return stats_; }
  const std::string& uri() const override { return uri_; }

  const CannelloniTunnelStats& tunnel_stats() const { return tunnel_; }
  /// The local UDP port bound (the kernel's choice when opened with local=0).
  std::uint16_t local_port() const { return local_port_; }
  /// Frames packed but not yet sent (batch=on).
  std::uint16_t queued_frames() const { return writer_.frame_count(); }

 private:
  enum class Load { kLoaded, kEmpty, kBusy };
  // Reads datagrams until one with a frame is loaded into reader_ (kLoaded), the socket is empty
  // (kEmpty), or 64 datagrams brought no frame (kBusy).
  Load LoadDatagram();

  std::string uri_;
  UniqueFd socket_;
  sockaddr_in peer_{};
  std::uint16_t local_port_ = 0;
  bool batch_ = false;
  bool connected_ = false;  // accept=peer: the socket is connected to peer_
  cannelloni::DatagramWriter writer_;
  std::uint8_t next_sequence_ = 0;
  cannelloni::DatagramReader reader_;
  cannelloni::SequenceTracker tracker_;
  std::array<std::uint8_t, cannelloni::kMaxReceiveDatagram> receive_buffer_{};
  CanTransportStats stats_;
  CannelloniTunnelStats tunnel_;
};

}  // namespace forcesync::hardware::can
