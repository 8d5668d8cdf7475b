#include "live/foxglove_server.h"

// Boost 1.74's Asio uses std::exchange in C++20 mode without including <utility> itself.
#include <utility>
// (kept before the Boost headers: the include blocks are sorted one by one)
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "live/client_message.h"
#include "live/live_message.h"
#include "live/spsc_queue.h"
#include "systems/framework/parameter_tuner.h"

#ifndef FORCESYNC_LIVE_PAGE_DIR
#define FORCESYNC_LIVE_PAGE_DIR ""
#endif

namespace forcesync::live {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr const char* kAllowFlag = "--live-allow-non-loopback";

/// The address a host option names ("localhost" is 127.0.0.1); nullopt if it is no IP literal.
std::optional<asio::ip::address> ParseHost(const std::string& host) {
  if (host == "localhost") return asio::ip::make_address_v4("127.0.0.1");
  boost::system::error_code ec;
  const asio::ip::address a = asio::ip::make_address(host, ec);
  if (ec) return std::nullopt;
  return a;
}

std::string Quote(std::string_view s) {
  std::string out;
  AppendJsonString(s, &out);
  return out;
}

std::string StatusJson(int level, std::string_view message) {
  return R"({"op":"status","level":)" + std::to_string(level) + R"(,"message":)" + Quote(message) +
         "}";
}

void AppendU32(uint32_t v, std::string* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void AppendU64(uint64_t v, std::string* out) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
uint64_t Nanoseconds(double t) {
  if (!(t > 0.0)) return 0;
  if (t > 1.8e10) return UINT64_MAX;
  return static_cast<uint64_t>(std::llround(t * 1e9));
}

std::string ContentType(const std::string& path) {
  auto ends = [&](const char* s) {
    const size_t n = std::strlen(s);
    return path.size() >= n && path.compare(path.size() - n, n, s) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".png")) return "image/png";
  return "application/octet-stream";
}

/// The files the page is made of: request path → file under the page folder. Nothing else is
/// served (no path from a request reaches the file system).
const std::map<std::string, std::string>& PageFiles() {
  static const std::map<std::string, std::string> files = {
      {"/", "index.html"},
      {"/index.html", "index.html"},
      {"/app.js", "app.js"},
      {"/vendor/uPlot.iife.min.js", "node_modules/uplot/dist/uPlot.iife.min.js"},
      {"/vendor/uPlot.min.css", "node_modules/uplot/dist/uPlot.min.css"},
  };
  return files;
}

struct ClientStats {
  int64_t id = 0;
  std::string remote;
  std::atomic<bool> connected{true};
  std::atomic<int64_t> sent{0};
  std::atomic<int64_t> dropped{0};
};

}  // namespace

void ParseLiveAddress(std::string_view text, FoxgloveServerOptions* options) {
  const std::string form =
      "--live '" + std::string(text) +
      "': expected [HOST:]PORT (e.g. 8765, 127.0.0.1:8765, [::1]:8765), PORT a whole number in "
      "[0, 65535] (0: any free port)";
  std::string_view host, port = text;
  if (!text.empty() && text.front() == '[') {
    const size_t close = text.find(']');
    if (close == std::string_view::npos || close + 1 >= text.size() || text[close + 1] != ':')
      throw std::invalid_argument(form);
    host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else if (const size_t colon = text.rfind(':'); colon != std::string_view::npos) {
    if (text.find(':') != colon)  // a bare IPv6 address: it needs brackets
      throw std::invalid_argument(form + "; write an IPv6 address in brackets");
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (host.empty()) throw std::invalid_argument(form);
  }
  int value = -1;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value < 0 ||
      value > 65535)
    throw std::invalid_argument(form);
  if (!host.empty()) options->host = std::string(host);
  options->port = value;
}

void ValidateFoxgloveServerOptions(const FoxgloveServerOptions& o) {
  const auto address = ParseHost(o.host);
  if (!address)
    throw std::invalid_argument("live: host '" + o.host +
                                "' is not an IP address; give an IPv4 or IPv6 literal (default "
                                "127.0.0.1) or localhost");
  if (!address->is_loopback() && !o.allow_non_loopback)
    throw std::invalid_argument(
        "live: address " + o.host +
        " is not a loopback address (127.0.0.0/8 or ::1); serving the run there exposes its "
        "signals" +
        (o.tuner != nullptr ? " and parameters" : "") + " to the network. Give " + kAllowFlag +
        " (FoxgloveServerOptions::allow_non_loopback) to allow it");
  if (o.port < 0 || o.port > 65535)
    throw std::invalid_argument("live: port " + std::to_string(o.port) +
                                " is out of range; allowed [0, 65535] (0: any free port)");
  if (o.queue_capacity < 16 || o.queue_capacity > (1 << 22))
    throw std::invalid_argument("live: queue capacity " + std::to_string(o.queue_capacity) +
                                " is out of range; allowed [16, 4194304] messages");
  if (o.client_buffer_bytes < (64 << 10) || o.client_buffer_bytes > (int64_t{1} << 30))
    throw std::invalid_argument("live: client buffer " + std::to_string(o.client_buffer_bytes) +
                                " bytes is out of range; allowed [65536, 1073741824]");
  if (!(o.drain_period >= 1e-4 && o.drain_period <= 1.0))
    throw std::invalid_argument("live: drain period " + std::to_string(o.drain_period) +
                                " s is out of range; allowed [0.0001, 1] s");
  if (o.name.empty()) throw std::invalid_argument("live: the server name is empty");
}

class FoxgloveServer::Impl {
 public:
  class WsSession;
  class HttpSession;

  explicit Impl(FoxgloveServerOptions options)
      : options_(std::move(options)),
        queue_(static_cast<size_t>(options_.queue_capacity)),
        timer_(ioc_) {
    if (options_.page_directory.empty()) options_.page_directory = FORCESYNC_LIVE_PAGE_DIR;
  }

  FoxgloveServerOptions options_;
  asio::io_context ioc_;
  std::optional<tcp::acceptor> acceptor_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  tcp::endpoint bound_;
  SpscQueue<LiveMessage> queue_;
  asio::steady_timer timer_;

  mutable std::mutex channels_mutex_;
  std::map<int, std::shared_ptr<const LiveChannel>> channels_;
  int next_channel_id_ = 1;

  std::atomic<int64_t> published_{0}, dropped_queue_{0}, sent_{0};
  std::atomic<double> latest_time_{-1.0};
  double sent_time_ = -1.0;

  // Server thread only.
  std::vector<std::shared_ptr<WsSession>> sessions_;
  std::string payload_;  ///< reused formatting buffer
  std::vector<double> parameter_values_;

  mutable std::mutex stats_mutex_;
  std::vector<std::shared_ptr<ClientStats>> stats_;
  int64_t next_client_ = 1;

  std::shared_ptr<const LiveChannel> FindChannel(int id) const {
    std::lock_guard<std::mutex> lock(channels_mutex_);
    const auto it = channels_.find(id);
    return it == channels_.end() ? nullptr : it->second;
  }

  std::string ChannelJson(int id, const LiveChannel& c) const {
    return R"({"id":)" + std::to_string(id) + R"(,"topic":)" + Quote(c.topic()) +
           R"(,"encoding":"json","schemaName":)" + Quote(c.schema_name()) +
           R"(,"schemaEncoding":"jsonschema","schema":)" + Quote(c.JsonSchema()) + "}";
  }

  std::string AdvertiseAllJson() const {
    std::lock_guard<std::mutex> lock(channels_mutex_);
    std::string s = R"({"op":"advertise","channels":[)";
    bool first = true;
    for (const auto& [id, c] : channels_) {
      if (!first) s += ',';
      first = false;
      s += ChannelJson(id, *c);
    }
    return s + "]}";
  }

  std::string ServerInfoJson() const {
    std::string caps = R"(["time")";
    if (options_.tuner != nullptr) caps += R"(,"parameters","parametersSubscribe")";
    caps += "]";
    std::string meta = "{";
    if (options_.tuner != nullptr) {
      const systems::ParameterTuner& t = *options_.tuner;
      std::string list = "[";
      for (size_t i = 0; i < t.parameters().size(); ++i) {
        const systems::ParameterInfo& p = t.parameters()[i];
        if (i) list += ',';
        list += R"({"name":)" + Quote(p.name) + R"(,"unit":)" + Quote(p.unit) + R"(,"min":)";
        AppendJsonNumber(p.lower, &list);
        list += R"(,"max":)";
        AppendJsonNumber(p.upper, &list);
        list += R"(,"default":)";
        AppendJsonNumber(p.default_value, &list);
        list += R"(,"ramp_time":)";
        AppendJsonNumber(p.ramp_time, &list);
        list += std::string(R"(,"settable":)") +
                (t.IsSettable(static_cast<int>(i)) ? "true" : "false") + "}";
      }
      list += "]";
      meta += R"("parameters":)" + Quote(list) + ",";
      meta += std::string(R"("tuning":)") + (t.setting_enabled() ? R"("on")" : R"("off")") + ",";
    }
    meta += R"("time":"the run's time (simulated or on the controller's clock), in ns"})";
    return R"({"op":"serverInfo","name":)" + Quote(options_.name) + R"(,"capabilities":)" + caps +
           R"(,"supportedEncodings":["json"],"metadata":)" + meta + "}";
  }

  /// parameterValues of `indices`: their current values, or `values` (the targets of a
  /// setParameters: a ramped parameter reaches them over its ramp time) if given.
  std::string ParameterValuesJson(const std::vector<int>& indices,
                                  const std::optional<std::string>& id,
                                  const std::vector<double>* values = nullptr) const {
    std::string s = R"({"op":"parameterValues","parameters":[)";
    for (size_t k = 0; k < indices.size(); ++k) {
      const int i = indices[k];
      if (k) s += ',';
      s += R"({"name":)" + Quote(options_.tuner->parameters()[i].name) + R"(,"value":)";
      AppendJsonNumber(values != nullptr ? (*values)[k] : options_.tuner->Value(i), &s);
      s += R"(,"type":"float64"})";
    }
    s += "]";
    if (id) s += R"(,"id":)" + Quote(*id);
    return s + "}";
  }

  void Accept();
  void Drain();
  void Broadcast(const std::string& text);
  void RemoveSession(const WsSession* s);
};

// ---------------------------------------------------------------- a WebSocket client

class FoxgloveServer::Impl::WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, Impl* server, std::shared_ptr<ClientStats> stats)
      : ws_(std::move(socket)), server_(server), stats_(std::move(stats)) {}

  void Run(http::request<http::string_body> request) {
    websocket::stream_base::timeout timeouts{};
    timeouts.handshake_timeout = std::chrono::seconds(30);
    timeouts.idle_timeout = websocket::stream_base::none();
    timeouts.keep_alive_pings = false;
    ws_.set_option(timeouts);
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, "forcesync-live");
    }));
    // A client message larger than this is refused by Beast (close code 1009).
    ws_.read_message_max(1 << 20);
    request_ = std::move(request);
    ws_.async_accept(request_,
                     [self = shared_from_this()](beast::error_code ec) { self->OnAccept(ec); });
  }

  /// Queues a frame; `droppable` frames (message data, time) are dropped and counted while the
  /// client has more than the buffer limit waiting.
  void Send(std::string data, bool text, bool droppable) {
    if (closed_) return;
    if (droppable && queued_bytes_ > server_->options_.client_buffer_bytes) {
      stats_->dropped.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    if (droppable) stats_->sent.fetch_add(1, std::memory_order_relaxed);
    queued_bytes_ += static_cast<int64_t>(data.size());
    queue_.push_back({std::move(data), text});
    if (!writing_) DoWrite();
  }
  void Status(int level, std::string_view message) {
    Send(StatusJson(level, message), true, false);
  }

  void Close() {
    if (closed_) return;
    closed_ = true;
    stats_->connected.store(false);
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
  }
  bool open() const { return open_ && !closed_; }

  // Subscriptions: subscription id → channel; for the drain: channel → subscription ids.
  std::map<uint32_t, int> subscriptions_;
  std::set<int> parameter_subscriptions_;
  std::map<int, double> parameter_sent_;
  struct PendingReply {
    long ticket;
    std::optional<std::string> id;
    std::vector<int> indices;
    std::vector<double> targets;
  };
  std::vector<PendingReply> pending_;

 private:
  struct Frame {
    std::string data;
    bool text;
  };

  void OnAccept(beast::error_code ec) {
    if (ec) return Fail();
    open_ = true;
    Send(server_->ServerInfoJson(), true, false);
    Send(server_->AdvertiseAllJson(), true, false);
    DoRead();
  }

  void DoRead() {
    ws_.async_read(buffer_,
                   [self = shared_from_this()](beast::error_code ec, size_t) { self->OnRead(ec); });
  }

  void OnRead(beast::error_code ec) {
    if (ec) {
      if (ec == websocket::error::message_too_big) {
        // Beast closes the stream after this error; nothing can be sent on it any more.
        stats_->connected.store(false);
      }
      return Fail();
    }
    if (ws_.got_text()) {
      const std::string text = beast::buffers_to_string(buffer_.data());
      buffer_.consume(buffer_.size());
      Handle(text);
    } else {
      const auto data = buffer_.data();
      const std::span<const uint8_t> bytes(static_cast<const uint8_t*>(data.data()), data.size());
      Status(2, DescribeBinaryClientMessage(bytes));
      buffer_.consume(buffer_.size());
    }
    if (!closed_) DoRead();
  }

  void Handle(const std::string& text) {
    ParsedClientMessage parsed = ParseClientMessage(text);
    if (!parsed.message) return Status(2, parsed.error);
    const ClientMessage& m = *parsed.message;
    systems::ParameterTuner* tuner = server_->options_.tuner;
    switch (m.op) {
      case ClientMessage::Op::kSubscribe:
        for (const auto& s : m.subscriptions) {
          if (subscriptions_.count(s.id)) {
            Status(2, "subscribe: subscription id " + std::to_string(s.id) +
                          " is already in use; unsubscribe it first or take another");
            continue;
          }
          if (!server_->FindChannel(static_cast<int>(s.channel_id))) {
            Status(2, "subscribe: no channel " + std::to_string(s.channel_id) +
                          " (the advertise message lists the channels)");
            continue;
          }
          subscriptions_[s.id] = static_cast<int>(s.channel_id);
        }
        return;
      case ClientMessage::Op::kUnsubscribe:
        for (uint32_t id : m.subscription_ids)
          if (subscriptions_.erase(id) == 0)
            Status(1, "unsubscribe: no subscription " + std::to_string(id));
        return;
      case ClientMessage::Op::kGetParameters:
      case ClientMessage::Op::kSetParameters:
      case ClientMessage::Op::kSubscribeParameterUpdates:
      case ClientMessage::Op::kUnsubscribeParameterUpdates:
        break;
    }
    if (tuner == nullptr)
      return Status(2, "this run has no parameters (the server offers no parameters capability)");
    const int n = static_cast<int>(tuner->parameters().size());
    auto indices_of = [&](const std::vector<std::string>& names, const char* op) {
      std::vector<int> out;
      if (names.empty())
        for (int i = 0; i < n; ++i) out.push_back(i);
      for (const std::string& name : names) {
        const int i = tuner->IndexOf(name);
        if (i < 0)
          Status(1, std::string(op) + ": no parameter '" + name +
                        "' (getParameters with no names lists all " + std::to_string(n) + ")");
        else
          out.push_back(i);
      }
      return out;
    };
    switch (m.op) {
      case ClientMessage::Op::kGetParameters:
        Send(server_->ParameterValuesJson(indices_of(m.parameter_names, "getParameters"), m.id),
             true, false);
        return;
      case ClientMessage::Op::kSetParameters: {
        PendingReply reply{0, m.id, {}, {}};
        for (const auto& a : m.assignments) {
          const systems::ParameterRequestResult r = tuner->Request(a.name, a.value);
          if (!r.accepted) {
            Status(2, "setParameters: " + r.reason);
            continue;
          }
          reply.ticket = std::max(reply.ticket, r.ticket);
          reply.indices.push_back(tuner->IndexOf(a.name));
          reply.targets.push_back(a.value);
        }
        if (reply.ticket > 0 && reply.id) pending_.push_back(std::move(reply));
        return;
      }
      case ClientMessage::Op::kSubscribeParameterUpdates:
        for (int i : indices_of(m.parameter_names, "subscribeParameterUpdates"))
          parameter_subscriptions_.insert(i);
        return;
      case ClientMessage::Op::kUnsubscribeParameterUpdates:
        if (m.parameter_names.empty()) parameter_subscriptions_.clear();
        for (int i : indices_of(m.parameter_names, "unsubscribeParameterUpdates")) {
          parameter_subscriptions_.erase(i);
          parameter_sent_.erase(i);
        }
        return;
      default:
        return;
    }
  }

  void DoWrite() {
    if (closed_ || queue_.empty()) {
      writing_ = false;
      return;
    }
    writing_ = true;
    ws_.text(queue_.front().text);
    ws_.async_write(
        asio::buffer(queue_.front().data),
        [self = shared_from_this()](beast::error_code ec, size_t) { self->OnWrite(ec); });
  }

  void OnWrite(beast::error_code ec) {
    if (ec) return Fail();
    queued_bytes_ -= static_cast<int64_t>(queue_.front().data.size());
    queue_.pop_front();
    DoWrite();
  }

  void Fail() {
    Close();
    server_->RemoveSession(this);
  }

  websocket::stream<beast::tcp_stream> ws_;
  http::request<http::string_body> request_;  ///< the upgrade request, alive until accepted
  Impl* server_;
  std::shared_ptr<ClientStats> stats_;
  beast::flat_buffer buffer_;
  std::deque<Frame> queue_;
  int64_t queued_bytes_ = 0;
  bool writing_ = false;
  bool open_ = false;
  bool closed_ = false;
};

// ---------------------------------------------------------------- HTTP: the page, the upgrade

class FoxgloveServer::Impl::HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, Impl* server) : stream_(std::move(socket)), server_(server) {}

  void Run() { DoRead(); }

 private:
  void DoRead() {
    request_ = {};
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(
        stream_, buffer_, request_,
        [self = shared_from_this()](beast::error_code ec, size_t) { self->OnRead(ec); });
  }

  void OnRead(beast::error_code ec) {
    if (ec) {
      beast::error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
      return;
    }
    if (websocket::is_upgrade(request_)) return Upgrade();
    Serve();
  }

  void Upgrade() {
    const std::string offered(request_[http::field::sec_websocket_protocol]);
    bool found = false;
    std::stringstream list(offered);
    for (std::string item; std::getline(list, item, ',');) {
      item.erase(0, item.find_first_not_of(" \t"));
      item.erase(item.find_last_not_of(" \t") + 1);
      found = found || item == kSubprotocol;
    }
    if (!found)
      return Respond(
          http::status::bad_request,
          "this server speaks the Foxglove WebSocket protocol: request the subprotocol " +
              std::string(kSubprotocol) + " (Sec-WebSocket-Protocol)\n",
          "text/plain; charset=utf-8", false);
    stream_.expires_never();
    auto stats = std::make_shared<ClientStats>();
    {
      beast::error_code ec;
      const tcp::endpoint remote = stream_.socket().remote_endpoint(ec);
      stats->remote = ec ? "?" : remote.address().to_string() + ":" + std::to_string(remote.port());
      std::lock_guard<std::mutex> lock(server_->stats_mutex_);
      stats->id = server_->next_client_++;
      server_->stats_.push_back(stats);
    }
    auto session = std::make_shared<WsSession>(stream_.release_socket(), server_, std::move(stats));
    server_->sessions_.push_back(session);
    session->Run(std::move(request_));
  }

  void Serve() {
    if (request_.method() != http::verb::get && request_.method() != http::verb::head)
      return Respond(http::status::method_not_allowed, "only GET and HEAD are served\n",
                     "text/plain; charset=utf-8", request_.keep_alive());
    std::string target(request_.target());
    target = target.substr(0, target.find('?'));
    const auto& files = PageFiles();
    const auto it = files.find(target);
    if (it == files.end())
      return Respond(http::status::not_found, "not found: " + target + " (the live page is at /)\n",
                     "text/plain; charset=utf-8", request_.keep_alive());
    const std::string path = server_->options_.page_directory + "/" + it->second;
    std::ifstream in(path, std::ios::binary);
    if (!in)
      return Respond(
          http::status::internal_server_error,
          "the live page's file " + path + " is missing (build the target forcesync_live_page)\n",
          "text/plain; charset=utf-8", request_.keep_alive());
    std::ostringstream body;
    body << in.rdbuf();
    Respond(http::status::ok, body.str(), ContentType(it->second), request_.keep_alive());
  }

  void Respond(http::status status, std::string body, const std::string& type, bool keep_alive) {
    auto res = std::make_shared<http::response<http::string_body>>(status, request_.version());
    res->set(http::field::server, "forcesync-live");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(keep_alive);
    const bool head = request_.method() == http::verb::head;
    res->body() = std::move(body);
    res->prepare_payload();
    if (head) res->body().clear();
    http::async_write(stream_, *res,
                      [self = shared_from_this(), res, keep_alive](beast::error_code ec, size_t) {
                        if (ec || !keep_alive) {
                          beast::error_code ignored;
                          self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
                          return;
                        }
                        self->DoRead();
                      });
  }

  beast::tcp_stream stream_;
  Impl* server_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
};

// ---------------------------------------------------------------- the server's thread

void FoxgloveServer::Impl::Accept() {
  acceptor_->async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec == asio::error::operation_aborted || !acceptor_->is_open()) return;
    } else {
      std::make_shared<HttpSession>(std::move(socket), this)->Run();
    }
    Accept();
  });
}

void FoxgloveServer::Impl::RemoveSession(const WsSession* s) {
  sessions_.erase(std::remove_if(sessions_.begin(), sessions_.end(),
                                 [s](const std::shared_ptr<WsSession>& p) { return p.get() == s; }),
                  sessions_.end());
}

void FoxgloveServer::Impl::Broadcast(const std::string& text) {
  for (const auto& s : sessions_)
    if (s->open()) s->Send(text, true, false);
}

void FoxgloveServer::Impl::Drain() {
  // Message data: formatted once per message, framed once per subscription.
  std::vector<std::pair<WsSession*, uint32_t>> targets;
  int budget = options_.queue_capacity;  // bounded work per drain; the rest waits for the next
  std::shared_ptr<const LiveChannel> channel;
  while (budget-- > 0 && queue_.Consume([&](const LiveMessage& m) {
    targets.clear();
    for (const auto& s : sessions_) {
      if (!s->open()) continue;
      for (const auto& [sub, ch] : s->subscriptions_)
        if (ch == m.channel) targets.emplace_back(s.get(), sub);
    }
    if (targets.empty()) return;
    channel = FindChannel(m.channel);
    if (!channel) return;  // removed while its messages were queued
    std::string_view texts[LiveMessage::kMaxTexts];
    for (int i = 0; i < m.num_texts; ++i) texts[i] = m.texts[i];
    payload_.clear();
    channel->FormatPayload(m.time, std::span<const double>(m.numbers, m.num_numbers),
                           std::span<const std::string_view>(texts, m.num_texts), &payload_);
    const uint64_t ns = Nanoseconds(m.time);
    for (const auto& [session, sub] : targets) {
      std::string frame;
      frame.reserve(13 + payload_.size());
      frame.push_back(1);
      AppendU32(sub, &frame);
      AppendU64(ns, &frame);
      frame += payload_;
      session->Send(std::move(frame), false, true);
      sent_.fetch_add(1, std::memory_order_relaxed);
    }
  })) {
  }
  // The run's time.
  const double t = latest_time_.load(std::memory_order_relaxed);
  if (t >= 0.0 && t != sent_time_) {
    sent_time_ = t;
    std::string frame;
    frame.push_back(2);
    AppendU64(Nanoseconds(t), &frame);
    for (const auto& s : sessions_)
      if (s->open()) s->Send(frame, false, true);
  }
  // Parameters: answers to setParameters once applied, updates to subscribers.
  if (options_.tuner != nullptr) {
    const long applied = options_.tuner->applied_ticket();
    for (const auto& s : sessions_) {
      if (!s->open()) continue;
      auto& pending = s->pending_;
      for (auto it = pending.begin(); it != pending.end();) {
        if (it->ticket <= applied) {
          s->Send(ParameterValuesJson(it->indices, it->id, &it->targets), true, false);
          it = pending.erase(it);
        } else {
          ++it;
        }
      }
      std::vector<int> changed;
      for (int i : s->parameter_subscriptions_) {
        const double v = options_.tuner->Value(i);
        const auto sent = s->parameter_sent_.find(i);
        if (sent == s->parameter_sent_.end() || sent->second != v) {
          changed.push_back(i);
          s->parameter_sent_[i] = v;
        }
      }
      if (!changed.empty()) s->Send(ParameterValuesJson(changed, std::nullopt), true, false);
    }
  }
  timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options_.drain_period)));
  timer_.async_wait([this](beast::error_code ec) {
    if (!ec) Drain();
  });
}

// ---------------------------------------------------------------- the public face

FoxgloveServer::FoxgloveServer(FoxgloveServerOptions options) {
  ValidateFoxgloveServerOptions(options);
  impl_ = std::make_unique<Impl>(std::move(options));
}

FoxgloveServer::~FoxgloveServer() { Stop(); }

int FoxgloveServer::AddChannel(LiveChannel channel) {
  int id;
  std::shared_ptr<const LiveChannel> c = std::make_shared<const LiveChannel>(std::move(channel));
  {
    std::lock_guard<std::mutex> lock(impl_->channels_mutex_);
    for (const auto& [other_id, other] : impl_->channels_)
      if (other->topic() == c->topic())
        throw std::invalid_argument("live: a channel with topic '" + c->topic() +
                                    "' exists already (id " + std::to_string(other_id) + ")");
    id = impl_->next_channel_id_++;
    impl_->channels_[id] = c;
  }
  if (running()) {
    const std::string text =
        R"({"op":"advertise","channels":[)" + impl_->ChannelJson(id, *c) + "]}";
    asio::post(impl_->ioc_, [impl = impl_.get(), text] { impl->Broadcast(text); });
  }
  return id;
}

void FoxgloveServer::RemoveChannel(int channel_id) {
  {
    std::lock_guard<std::mutex> lock(impl_->channels_mutex_);
    if (impl_->channels_.erase(channel_id) == 0)
      throw std::out_of_range("live: no channel " + std::to_string(channel_id) + " to remove");
  }
  if (running()) {
    const std::string text =
        R"({"op":"unadvertise","channelIds":[)" + std::to_string(channel_id) + "]}";
    asio::post(impl_->ioc_, [impl = impl_.get(), text, channel_id] {
      for (const auto& s : impl->sessions_)
        for (auto it = s->subscriptions_.begin(); it != s->subscriptions_.end();)
          it = it->second == channel_id ? s->subscriptions_.erase(it) : std::next(it);
      impl->Broadcast(text);
    });
  }
}

const LiveChannel& FoxgloveServer::channel(int channel_id) const {
  std::lock_guard<std::mutex> lock(impl_->channels_mutex_);
  const auto it = impl_->channels_.find(channel_id);
  if (it == impl_->channels_.end())
    throw std::out_of_range("live: no channel " + std::to_string(channel_id));
  return *it->second;
}

void FoxgloveServer::Start() {
  if (running()) return;
  Impl& s = *impl_;
  const asio::ip::address address = *ParseHost(s.options_.host);
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(s.options_.port));
  s.acceptor_.emplace(s.ioc_);
  beast::error_code ec;
  auto fail = [&](const char* what) {
    s.acceptor_.reset();
    throw std::runtime_error("live: cannot " + std::string(what) + " " + s.options_.host + ":" +
                             std::to_string(s.options_.port) + ": " + ec.message());
  };
  s.acceptor_->open(endpoint.protocol(), ec);
  if (ec) fail("open a socket for");
  s.acceptor_->set_option(asio::socket_base::reuse_address(true), ec);
  s.acceptor_->bind(endpoint, ec);
  if (ec) fail("bind");
  s.acceptor_->listen(asio::socket_base::max_listen_connections, ec);
  if (ec) fail("listen on");
  s.bound_ = s.acceptor_->local_endpoint();
  s.Accept();
  asio::post(s.ioc_, [impl = impl_.get()] { impl->Drain(); });
  s.running_.store(true);
  // A thread inherits its creator's scheduling and CPU pinning: started from a real-time thread
  // (SCHED_FIFO, pinned to its core: hardware/realtime), the server would compete with the tick it
  // must never delay, on the tick's own core. It always runs as an ordinary thread, and off the
  // creator's cores when the creator is pinned to some of the machine's cores only.
  cpu_set_t creator{}, others{};
  CPU_ZERO(&others);
  if (sched_getaffinity(0, sizeof creator, &creator) == 0) {
    const long online = sysconf(_SC_NPROCESSORS_ONLN);
    for (int cpu = 0; cpu < online && cpu < CPU_SETSIZE; ++cpu)
      if (!CPU_ISSET(cpu, &creator)) CPU_SET(cpu, &others);
  }
  s.thread_ = std::thread([impl = impl_.get(), others] {
    sched_param normal{};
    normal.sched_priority = 0;
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
    if (CPU_COUNT(&others) > 0) pthread_setaffinity_np(pthread_self(), sizeof others, &others);
    impl->ioc_.run();
  });
}

void FoxgloveServer::Stop() {
  if (!impl_ || !impl_->running_.exchange(false)) return;
  Impl& s = *impl_;
  asio::post(s.ioc_, [impl = &s] {
    beast::error_code ec;
    impl->acceptor_->close(ec);
    impl->timer_.cancel();
    for (const auto& session : impl->sessions_) session->Close();
    impl->ioc_.stop();
  });
  if (s.thread_.joinable()) s.thread_.join();
  s.sessions_.clear();
  s.acceptor_.reset();
}

bool FoxgloveServer::running() const { return impl_->running_.load(); }

std::string FoxgloveServer::address() const { return impl_->bound_.address().to_string(); }
int FoxgloveServer::port() const { return impl_->bound_.port(); }
std::string FoxgloveServer::url() const {
  const asio::ip::address a = impl_->bound_.address();
  const std::string host = a.is_v6() ? "[" + a.to_string() + "]" : a.to_string();
  return "http://" + host + ":" + std::to_string(port()) + "/";
}

std::string FoxgloveServer::StartMessage() const {
  std::string out;
  if (!impl_->bound_.address().is_loopback())
    out = "live: WARNING: serving on " + address() +
          ", which is not a loopback address: anyone who can reach it sees the run" +
          (impl_->options_.tuner != nullptr && impl_->options_.tuner->setting_enabled()
               ? " and can change its parameters"
               : "") +
          "\n";
  std::string ws = url();
  ws.replace(0, 4, "ws");
  return out + "live: serving " + url() + " (the page) and " + ws + " (Foxglove WebSocket, " +
         kSubprotocol + ")";
}

bool FoxgloveServer::Publish(int channel_id, double t, std::span<const double> numbers,
                             std::span<const std::string_view> texts) {
  Impl& s = *impl_;
  s.published_.fetch_add(1, std::memory_order_relaxed);
  const bool ok = s.queue_.Emplace([&](LiveMessage& m) {
    m.channel = channel_id;
    m.time = t;
    m.num_numbers = static_cast<int16_t>(
        std::min<size_t>(numbers.size(), static_cast<size_t>(LiveMessage::kMaxNumbers)));
    std::copy(numbers.begin(), numbers.begin() + m.num_numbers, m.numbers);
    m.num_texts = static_cast<int16_t>(
        std::min<size_t>(texts.size(), static_cast<size_t>(LiveMessage::kMaxTexts)));
    for (int i = 0; i < m.num_texts; ++i) {
      const size_t n = std::min<size_t>(texts[i].size(), LiveMessage::kMaxTextLength);
      std::memcpy(m.texts[i], texts[i].data(), n);
      m.texts[i][n] = '\0';
    }
  });
  if (!ok) s.dropped_queue_.fetch_add(1, std::memory_order_relaxed);
  return ok;
}

void FoxgloveServer::PublishTime(double t) {
  impl_->latest_time_.store(t, std::memory_order_relaxed);
}

LiveCounters FoxgloveServer::counters() const {
  LiveCounters c;
  c.published = impl_->published_.load();
  c.dropped_in_queue = impl_->dropped_queue_.load();
  c.sent = impl_->sent_.load();
  std::lock_guard<std::mutex> lock(impl_->stats_mutex_);
  c.clients_total = static_cast<int64_t>(impl_->stats_.size());
  for (const auto& st : impl_->stats_)
    c.clients.push_back(
        {st->id, st->remote, st->connected.load(), st->sent.load(), st->dropped.load()});
  return c;
}

int FoxgloveServer::num_clients() const {
  std::lock_guard<std::mutex> lock(impl_->stats_mutex_);
  int n = 0;
  for (const auto& st : impl_->stats_) n += st->connected.load() ? 1 : 0;
  return n;
}

}  // namespace forcesync::live
