#include "live/client_message.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace forcesync::live {
namespace {

using nlohmann::json;

constexpr const char* kUnderstood =
    "subscribe, unsubscribe, getParameters, setParameters, subscribeParameterUpdates, "
    "unsubscribeParameterUpdates";

std::string Cut(std::string_view s) {
  return s.size() <= 60 ? std::string(s) : std::string(s.substr(0, 60)) + "…";
}

/// A uint32 from a JSON number (integer, 0 ≤ v < 2^32).
bool ReadId(const json& v, uint32_t* out) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<uint64_t>();
    if (u > 0xffffffffull) return false;
    *out = static_cast<uint32_t>(u);
    return true;
  }
  if (v.is_number_integer()) {
    const auto i = v.get<int64_t>();
    if (i < 0 || i > 0xffffffffll) return false;
    *out = static_cast<uint32_t>(i);
    return true;
  }
  return false;
}

ParsedClientMessage Fail(std::string why) { return {std::nullopt, std::move(why)}; }

bool ReadNames(const json& msg, const char* op, std::vector<std::string>* names, std::string* error,
               bool required) {
  const auto it = msg.find("parameterNames");
  if (it == msg.end()) {
    if (required)
      *error = std::string(op) + ": \"parameterNames\" (an array of strings) is missing";
    return !required;
  }
  if (!it->is_array()) {
    *error = std::string(op) + ": \"parameterNames\" must be an array of strings";
    return false;
  }
  if (it->size() > kMaxItems) {
    *error = std::string(op) + ": " + std::to_string(it->size()) + " names; at most " +
             std::to_string(kMaxItems) + " in one message";
    return false;
  }
  for (const json& n : *it) {
    if (!n.is_string()) {
      *error = std::string(op) + ": every entry of \"parameterNames\" must be a string";
      return false;
    }
    names->push_back(n.get<std::string>());
  }
  return true;
}

bool ReadRequestId(const json& msg, const char* op, std::optional<std::string>* id,
                   std::string* error) {
  const auto it = msg.find("id");
  if (it == msg.end()) return true;
  if (!it->is_string()) {
    *error = std::string(op) + ": \"id\" must be a string";
    return false;
  }
  *id = it->get<std::string>();
  return true;
}

}  // namespace

ParsedClientMessage ParseClientMessage(std::string_view text) {
  json msg = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (msg.is_discarded())
    return Fail("malformed message: not JSON (every text message is a JSON object with an \"op\")");
  if (!msg.is_object()) return Fail("malformed message: a JSON object with an \"op\" is expected");
  const auto op_it = msg.find("op");
  if (op_it == msg.end() || !op_it->is_string())
    return Fail("malformed message: \"op\" (a string) is missing; this server understands " +
                std::string(kUnderstood));
  const std::string op = op_it->get<std::string>();
  ClientMessage out;
  std::string error;
  try {
    if (op == "subscribe") {
      out.op = ClientMessage::Op::kSubscribe;
      const auto it = msg.find("subscriptions");
      if (it == msg.end() || !it->is_array())
        return Fail("subscribe: \"subscriptions\" must be an array of {\"id\", \"channelId\"}");
      if (it->size() > kMaxItems)
        return Fail("subscribe: at most " + std::to_string(kMaxItems) + " subscriptions at once");
      for (const json& s : *it) {
        ClientMessage::Subscription sub{};
        if (!s.is_object() || !s.contains("id") || !s.contains("channelId") ||
            !ReadId(s["id"], &sub.id) || !ReadId(s["channelId"], &sub.channel_id))
          return Fail(
              "subscribe: every subscription must be {\"id\": n, \"channelId\": n} with whole "
              "numbers in [0, 2^32)");
        out.subscriptions.push_back(sub);
      }
    } else if (op == "unsubscribe") {
      out.op = ClientMessage::Op::kUnsubscribe;
      const auto it = msg.find("subscriptionIds");
      if (it == msg.end() || !it->is_array())
        return Fail("unsubscribe: \"subscriptionIds\" must be an array of subscription ids");
      if (it->size() > kMaxItems)
        return Fail("unsubscribe: at most " + std::to_string(kMaxItems) + " ids at once");
      for (const json& s : *it) {
        uint32_t id = 0;
        if (!ReadId(s, &id))
          return Fail("unsubscribe: every subscription id must be a whole number in [0, 2^32)");
        out.subscription_ids.push_back(id);
      }
    } else if (op == "getParameters") {
      out.op = ClientMessage::Op::kGetParameters;
      if (!ReadNames(msg, "getParameters", &out.parameter_names, &error, true) ||
          !ReadRequestId(msg, "getParameters", &out.id, &error))
        return Fail(error);
    } else if (op == "setParameters") {
      out.op = ClientMessage::Op::kSetParameters;
      if (!ReadRequestId(msg, "setParameters", &out.id, &error)) return Fail(error);
      const auto it = msg.find("parameters");
      if (it == msg.end() || !it->is_array())
        return Fail("setParameters: \"parameters\" must be an array of {\"name\", \"value\"}");
      if (it->size() > kMaxItems)
        return Fail("setParameters: at most " + std::to_string(kMaxItems) + " parameters at once");
      for (const json& p : *it) {
        if (!p.is_object() || !p.contains("name") || !p["name"].is_string())
          return Fail(
              "setParameters: every parameter must be {\"name\": string, \"value\": number}");
        const std::string name = p["name"].get<std::string>();
        const auto v = p.find("value");
        if (v == p.end() || !v->is_number())
          return Fail("setParameters: parameter '" + Cut(name) +
                      "': \"value\" must be a number (the run's parameters are float64; they "
                      "cannot be unset)");
        const double value = v->get<double>();
        if (!std::isfinite(value))
          return Fail("setParameters: parameter '" + Cut(name) + "': the value is not finite");
        if (p.contains("type") && !(p["type"].is_string() && p["type"] == "float64"))
          return Fail("setParameters: parameter '" + Cut(name) +
                      "': \"type\" must be \"float64\" or absent");
        out.assignments.push_back({name, value});
      }
    } else if (op == "subscribeParameterUpdates" || op == "unsubscribeParameterUpdates") {
      out.op = op == "subscribeParameterUpdates" ? ClientMessage::Op::kSubscribeParameterUpdates
                                                 : ClientMessage::Op::kUnsubscribeParameterUpdates;
      if (!ReadNames(msg, op.c_str(), &out.parameter_names, &error, true)) return Fail(error);
    } else if (op == "advertise" || op == "unadvertise") {
      return Fail("op '" + op +
                  "' needs the capability clientPublish, which this server does not "
                  "offer (it only sends)");
    } else if (op == "subscribeConnectionGraph" || op == "unsubscribeConnectionGraph") {
      return Fail("op '" + op +
                  "' needs the capability connectionGraph, which this server does not offer");
    } else if (op == "fetchAsset") {
      return Fail("op 'fetchAsset' needs the capability assets, which this server does not offer");
    } else {
      return Fail("unknown op '" + Cut(op) + "'; this server understands " + kUnderstood);
    }
  } catch (const std::exception& e) {
    // nlohmann's accessors on a value of an unexpected type; the checks above should prevent it.
    return Fail("malformed " + Cut(op) + " message: " + e.what());
  }
  return {std::move(out), {}};
}

std::string DescribeBinaryClientMessage(std::span<const uint8_t> data) {
  if (data.empty()) return "empty binary message; this server takes text (JSON) messages only";
  const int op = data[0];
  if (op == 1)
    return "binary op 1 (clientPublish message data) needs the capability clientPublish, which "
           "this server does not offer";
  if (op == 2)
    return "binary op 2 (service call request) needs the capability services, which this server "
           "does not offer";
  return "unknown binary op " + std::to_string(op) +
         "; this server takes text (JSON) messages only";
}

}  // namespace forcesync::live
