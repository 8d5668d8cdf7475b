#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace forcesync::live {

/// One client → server text message of the Foxglove WebSocket protocol (foxglove.websocket.v1)
/// that the live server understands, parsed and checked. Nothing here knows about sockets, so the
/// parser is fuzzed on its own (fuzz/client_message_fuzz.cc).
struct ClientMessage {
  enum class Op {
    kSubscribe,                    ///< subscriptions: (subscription id, channel id)
    kUnsubscribe,                  ///< subscription_ids
    kGetParameters,                ///< parameter_names (empty: all), id
    kSetParameters,                ///< assignments, id
    kSubscribeParameterUpdates,    ///< parameter_names (empty: all)
    kUnsubscribeParameterUpdates,  ///< parameter_names (empty: all)
  };
  struct Subscription {
    uint32_t id;
    uint32_t channel_id;
  };
  struct Assignment {
    std::string name;
    double value;
  };
  Op op = Op::kSubscribe;
  std::vector<Subscription> subscriptions;
  std::vector<uint32_t> subscription_ids;
  std::vector<std::string> parameter_names;
  std::vector<Assignment> assignments;
  std::optional<std::string> id;  ///< the request id of get/setParameters, echoed in the answer
};

/// The parse of one client message: the message, or why it was refused (the text of the status
/// message the server answers with: what was wrong and what is allowed).
struct ParsedClientMessage {
  std::optional<ClientMessage> message;
  std::string error;
};

/// Parses a text message. Never throws (a malformed or unknown message gives an error); caps:
/// at most kMaxItems subscriptions, ids or parameters per message.
ParsedClientMessage ParseClientMessage(std::string_view text);
/// The error for a binary client message (clientPublish and services are not offered).
std::string DescribeBinaryClientMessage(std::span<const uint8_t> data);

inline constexpr size_t kMaxItems = 4096;

}  // namespace forcesync::live
