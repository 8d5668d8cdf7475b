#include "live/live_channel.h"

#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>

#include "live/live_message.h"

namespace forcesync::live {

void AppendJsonNumber(double v, std::string* out) {
  if (!std::isfinite(v)) {
    out->append("null");
    return;
  }
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  out->append(buffer, ec == std::errc() ? end : buffer);
}

void AppendJsonString(std::string_view s, std::string* out) {
  static constexpr char kHex[] = "0123456789abcdef";
  out->push_back('"');
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out->append("\\\"");
        break;
      case '\\':
        out->append("\\\\");
        break;
      case '\n':
        out->append("\\n");
        break;
      case '\r':
        out->append("\\r");
        break;
      case '\t':
        out->append("\\t");
        break;
      default:
        if (c < 0x20) {
          out->append("\\u00");
          out->push_back(kHex[c >> 4]);
          out->push_back(kHex[c & 15]);
        } else {
          out->push_back(ch);
        }
    }
  }
  out->push_back('"');
}

LiveChannel::LiveChannel(std::string topic, std::string schema_name, std::vector<LiveField> fields)
    : topic_(std::move(topic)), schema_name_(std::move(schema_name)), fields_(std::move(fields)) {
  const std::string who = "live channel '" + topic_ + "': ";
  if (topic_.empty() || topic_[0] != '/')
    throw std::invalid_argument(who + "the topic must start with '/' (e.g. \"/trajectory/force\")");
  if (schema_name_.empty()) throw std::invalid_argument(who + "the schema name is empty");
  std::set<std::string> names;
  for (size_t i = 0; i < fields_.size(); ++i) {
    const LiveField& f = fields_[i];
    if (f.name.empty())
      throw std::invalid_argument(who + "field " + std::to_string(i) + " has no name");
    if (f.name == "t")
      throw std::invalid_argument(
          who + "field name \"t\" is reserved (every message has the run's time as \"t\")");
    if (!names.insert(f.name).second)
      throw std::invalid_argument(who + "field \"" + f.name + "\" appears twice");
    (f.kind == LiveField::Kind::kNumber ? number_fields_ : text_fields_)
        .push_back(static_cast<int>(i));
  }
  num_numbers_ = static_cast<int>(number_fields_.size());
  num_texts_ = static_cast<int>(text_fields_.size());
  if (num_numbers_ > LiveMessage::kMaxNumbers || num_texts_ > LiveMessage::kMaxTexts)
    throw std::invalid_argument(
        who + std::to_string(num_numbers_) + " numeric and " + std::to_string(num_texts_) +
        " text fields; allowed at most " + std::to_string(LiveMessage::kMaxNumbers) + " and " +
        std::to_string(LiveMessage::kMaxTexts) + " (split it into channels)");
}

std::string LiveChannel::JsonSchema() const {
  std::string s = R"({"$schema":"https://json-schema.org/draft/2020-12/schema","title":)";
  AppendJsonString(schema_name_, &s);
  s += R"(,"type":"object","properties":{"t":{"type":"number","description":"run time [s]"})";
  std::string required = R"(["t")";
  for (const LiveField& f : fields_) {
    s += ',';
    AppendJsonString(f.name, &s);
    s += f.kind == LiveField::Kind::kNumber ? R"(:{"type":["number","null"])"
                                            : R"(:{"type":"string")";
    if (!f.unit.empty()) {
      s += R"(,"description":)";
      AppendJsonString("[" + f.unit + "]", &s);
    }
    s += '}';
    required += ',';
    AppendJsonString(f.name, &required);
  }
  s += R"(},"required":)" + required + "]}";
  return s;
}

void LiveChannel::FormatPayload(double t, std::span<const double> numbers,
                                std::span<const std::string_view> texts, std::string* out) const {
  out->append(R"({"t":)");
  AppendJsonNumber(t, out);
  for (size_t i = 0; i < number_fields_.size() && i < numbers.size(); ++i) {
    out->push_back(',');
    AppendJsonString(fields_[number_fields_[i]].name, out);
    out->push_back(':');
    AppendJsonNumber(numbers[i], out);
  }
  for (size_t i = 0; i < text_fields_.size() && i < texts.size(); ++i) {
    out->push_back(',');
    AppendJsonString(fields_[text_fields_[i]].name, out);
    out->push_back(':');
    AppendJsonString(texts[i], out);
  }
  out->push_back('}');
}

}  // namespace forcesync::live
