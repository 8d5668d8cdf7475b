#pragma once

// A small WebSocket client on Boost.Beast for the live server's tests: connects over loopback
// with or without the Foxglove subprotocol, sends text or binary frames, reads frames with a
// timeout. Only tests include it (Beast stays out of the library's headers).
#include <utility>
// (kept first: Boost 1.74's Asio needs <utility> in C++20)
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <optional>
#include <string>

namespace forcesync::live::test {

class WsTestClient {
 public:
  struct Frame {
    bool text;
    std::string data;
  };

  /// Connects to 127.0.0.1:port and upgrades, offering `subprotocol` (none if empty). Throws
  /// boost::system::system_error if the server refuses.
  /// `receive_buffer` > 0: the socket's receive buffer [bytes] (small: a client that stalls
  /// fills it soon).
  explicit WsTestClient(int port, const std::string& subprotocol = "foxglove.websocket.v1",
                        int receive_buffer = 0)
      : ws_(ioc_) {
    namespace beast = boost::beast;
    auto& socket = beast::get_lowest_layer(ws_);
    if (receive_buffer > 0) {
      socket.socket().open(boost::asio::ip::tcp::v4());
      socket.socket().set_option(boost::asio::socket_base::receive_buffer_size(receive_buffer));
    }
    socket.connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"),
                                                  static_cast<unsigned short>(port)));
    ws_.set_option(beast::websocket::stream_base::decorator(
        [subprotocol](beast::websocket::request_type& req) {
          if (!subprotocol.empty())
            req.set(beast::http::field::sec_websocket_protocol, subprotocol);
        }));
    ws_.handshake(response_, "127.0.0.1", "/");
  }

  std::string accepted_subprotocol() const {
    return std::string(response_[boost::beast::http::field::sec_websocket_protocol]);
  }

  void SendText(const std::string& text) {
    ws_.text(true);
    ws_.write(boost::asio::buffer(text));
  }
  void SendBinary(const std::string& bytes) {
    ws_.binary(true);
    ws_.write(boost::asio::buffer(bytes));
  }

  /// The next frame, or nullopt after `timeout` (or if the connection closed).
  std::optional<Frame> Read(std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
    std::optional<Frame> out;
    bool done = false;
    buffer_.consume(buffer_.size());
    ws_.async_read(buffer_, [&](boost::beast::error_code ec, size_t) {
      done = true;
      if (ec) {
        closed_ = true;
        return;
      }
      out = Frame{ws_.got_text(), boost::beast::buffers_to_string(buffer_.data())};
    });
    ioc_.restart();
    ioc_.run_for(timeout);
    if (!done) {
      // Cancel the read and let its handler run, so the stream is usable again.
      boost::beast::get_lowest_layer(ws_).cancel();
      ioc_.restart();
      ioc_.run();
      return std::nullopt;
    }
    return out;
  }
  /// The next text frame whose text contains `needle` (skipping others), or nullopt.
  std::optional<std::string> ReadTextContaining(
      const std::string& needle,
      std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      auto f = Read(std::chrono::duration_cast<std::chrono::milliseconds>(
          end - std::chrono::steady_clock::now()));
      if (!f) return std::nullopt;
      if (f->text && f->data.find(needle) != std::string::npos) return f->data;
    }
    return std::nullopt;
  }
  bool closed() const { return closed_; }
  /// The underlying socket (to stop reading: a stalled client).
  boost::asio::ip::tcp::socket& socket() { return boost::beast::get_lowest_layer(ws_).socket(); }

 private:
  boost::asio::io_context ioc_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::websocket::response_type response_;
  boost::beast::flat_buffer buffer_;
  bool closed_ = false;
};

/// One HTTP GET over loopback: (status, body).
inline std::pair<int, std::string> HttpGet(int port, const std::string& target,
                                           const std::string& upgrade_protocol = "") {
  namespace beast = boost::beast;
  namespace http = beast::http;
  boost::asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"),
                                                static_cast<unsigned short>(port)));
  http::request<http::empty_body> req(http::verb::get, target, 11);
  req.set(http::field::host, "127.0.0.1");
  if (!upgrade_protocol.empty() || target == "/upgrade-without-protocol") {
    req.target("/");
    req.set(http::field::connection, "Upgrade");
    req.set(http::field::upgrade, "websocket");
    req.set(http::field::sec_websocket_version, "13");
    req.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
    if (upgrade_protocol != "-") req.set(http::field::sec_websocket_protocol, upgrade_protocol);
  }
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  beast::error_code ec;
  stream.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ec);
  return {static_cast<int>(res.result_int()), res.body()};
}

}  // namespace forcesync::live::test
