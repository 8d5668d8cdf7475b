#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "live/live_channel.h"

namespace forcesync::systems {
class ParameterTuner;
}

namespace forcesync::live {

/// Settings of a FoxgloveServer; ValidateFoxgloveServerOptions says what is allowed.
struct FoxgloveServerOptions {
  /// The address to bind: an IPv4 or IPv6 literal or "localhost". Anything that is not loopback
  /// (127.0.0.0/8, ::1) is refused unless allow_non_loopback is set.
  std::string host = "127.0.0.1";
  /// TCP port in [0, 65535]; 0 = any free port (FoxgloveServer::port() tells which).
  int port = 0;
  /// Allows an address that is not loopback (the command-line flag --live-allow-non-loopback):
  /// the run's signals and, with tuning on, its parameters are then reachable from the network.
  bool allow_non_loopback = false;
  std::string name = "forcesync";  ///< serverInfo's name
  /// Slots of the queue between the run and the server, in [16, 1 << 22].
  int queue_capacity = 16384;
  /// Bytes a client may have waiting to be sent, in [64 KiB, 1 GiB]: beyond, its message data and
  /// time messages are dropped (counted for that client) until it catches up.
  int64_t client_buffer_bytes = 4 << 20;
  /// How often the server's thread drains the queue and sends [s], in [1e-4, 1].
  double drain_period = 0.005;
  /// The folder the page is served from (index.html, app.js, node_modules/uplot/dist/); empty:
  /// the one the build made (FORCESYNC_LIVE_PAGE_DIR).
  std::string page_directory;
  /// The run's parameters: listed and set through the protocol's parameters capability (set only
  /// as the tuner allows: ParameterTuner::DisableSetting, SetReadOnly). nullptr: no parameters
  /// capability. Must outlive the server.
  systems::ParameterTuner* tuner = nullptr;
};

/// Reads the argument of `--live [HOST:]PORT` into options->host and options->port: "8765",
/// "127.0.0.1:8765", "localhost:0", "[::1]:8765". Throws std::invalid_argument naming the text and
/// the form expected. Only parses: ValidateFoxgloveServerOptions decides whether the host is
/// allowed.
void ParseLiveAddress(std::string_view text, FoxgloveServerOptions* options);

/// Throws std::invalid_argument, naming the option, the value and what is allowed, for options a
/// server cannot be made with — before any socket exists. A non-loopback host without
/// allow_non_loopback is refused naming the address and the flag that allows it.
void ValidateFoxgloveServerOptions(const FoxgloveServerOptions& options);

/// Counters of a server (FoxgloveServer::counters()), for the run's summary.
struct LiveCounters {
  int64_t published = 0;         ///< messages the run handed to Publish
  int64_t dropped_in_queue = 0;  ///< of those, dropped because the queue was full
  int64_t sent = 0;              ///< message data frames queued to clients
  int64_t clients_total = 0;     ///< connections that asked for the WebSocket upgrade
  struct Client {
    int64_t id;
    std::string remote;  ///< "127.0.0.1:54321"
    bool connected;
    int64_t sent;
    int64_t dropped;  ///< message data and time frames dropped for this client (slow)
  };
  std::vector<Client> clients;  ///< every client since the start, connected or not
};

/// A WebSocket server speaking the Foxglove WebSocket protocol (subprotocol
/// foxglove.websocket.v1) on Boost.Beast, in a thread of its own, so that Foxglove Studio,
/// PlotJuggler and the page it serves show a run while it happens. On one port:
/// - HTTP GET / and the page's assets (the live page, plotting the channels);
/// - the WebSocket upgrade with the subprotocol (refused with HTTP 400 without it), then:
///   serverInfo (capabilities "time", and "parameters", "parametersSubscribe" with a tuner;
///   metadata "parameters": the JSON list of the parameters with unit, range, ramp and whether
///   they can be set), advertise of every channel (encoding json, a JSON schema each),
///   unadvertise when a channel is removed, subscribe/unsubscribe, binary message data (opcode 1:
///   subscription id, the run's time in ns, the JSON payload), binary time messages (opcode 2,
///   the run's time), getParameters/setParameters/parameterValues, subscribeParameterUpdates, and a
///   status message (level, message) for every refusal and every unknown or malformed message.
///
/// Threads: the run's thread calls Publish/PublishTime (lock-free, allocation-free: a bounded
/// SpscQueue of LiveMessage; a full queue drops and counts); the server's thread formats and sends.
/// Each client has its own send queue: a client that reads slowly or not at all loses message data
/// (counted per client), never holding back the server, the other clients or the run. A client
/// message larger than 1 MiB ends that client's connection with WebSocket close code 1009 (too
/// big), the protocol's own refusal; every other bad message gets a status and the connection
/// stays.
class FoxgloveServer {
 public:
  /// Validates `options` (ValidateFoxgloveServerOptions); binds nothing yet.
  explicit FoxgloveServer(FoxgloveServerOptions options);
  ~FoxgloveServer();  ///< Stop()s
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// Adds a channel (before or after Start: connected clients get an advertise). Returns its id.
  /// Not from the run's tick: it allocates.
  int AddChannel(LiveChannel channel);
  /// Removes a channel (clients get an unadvertise; its messages still queued are dropped).
  void RemoveChannel(int channel_id);
  /// The channel of that id (std::out_of_range if there is none); valid until it is removed.
  const LiveChannel& channel(int channel_id) const;

  /// Binds and listens, starts the server's thread. Throws std::runtime_error naming the address
  /// and the reason if the address cannot be bound.
  void Start();
  /// Closes every connection and joins the server's thread; idempotent.
  void Stop();
  bool running() const;

  /// The bound address and port (after Start), and "http://address:port/".
  std::string address() const;
  int port() const;
  std::string url() const;
  /// "live: serving http://127.0.0.1:8765/ (Foxglove WebSocket foxglove.websocket.v1)", with a
  /// warning line first if the address is not loopback: what a command prints on start.
  std::string StartMessage() const;

  // --- the run's thread (one producer) ---
  /// Queues one message of channel `channel_id` at run time t [s]: `numbers` in the order of the
  /// channel's numeric fields, `texts` of its text fields (cut to LiveMessage::kMaxTextLength).
  /// Never blocks, never allocates; false if the queue was full (dropped, counted).
  bool Publish(int channel_id, double t, std::span<const double> numbers,
               std::span<const std::string_view> texts = {});
  /// The run's time [s] for the time messages (sent at most once per drain period).
  void PublishTime(double t);

  LiveCounters counters() const;
  int num_clients() const;  ///< connected WebSocket clients

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace forcesync::live
