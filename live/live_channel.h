#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace forcesync::live {

/// One field of a LiveChannel: its name, whether it is a number or a text, its unit ("" for none).
struct LiveField {
  enum class Kind { kNumber, kText };
  std::string name;
  Kind kind = Kind::kNumber;
  std::string unit;  ///< "" for none
};

/// A channel the live server advertises (Foxglove `advertise`, encoding "json"): a topic, a schema
/// name and its fields. Every message on it is one JSON object {"t": run time [s], field: value,
/// …}: the numeric fields in order, then the text fields. Its JSON schema (JsonSchema()) says the
/// same, with each field's unit in its description.
///
/// Limits (LiveMessage): at most 32 numeric and 2 text fields; names unique, not "t", non-empty.
class LiveChannel {
 public:
  /// Refuses (std::invalid_argument naming the channel and what is allowed) an empty or
  /// non-'/'-led topic, too many fields, empty, duplicate or reserved ("t") names.
  LiveChannel(std::string topic, std::string schema_name, std::vector<LiveField> fields);

  const std::string& topic() const { return topic_; }
  const std::string& schema_name() const { return schema_name_; }
  const std::vector<LiveField>& fields() const { return fields_; }
  int num_numbers() const { return num_numbers_; }
  int num_texts() const { return num_texts_; }

  /// The JSON schema of its messages (draft 2020-12, "type": "object").
  std::string JsonSchema() const;
  /// Appends the JSON text of one message to `out`: numbers in the shortest form that reads back
  /// to the same double (non-finite ones as null), texts escaped. Missing values are left out.
  void FormatPayload(double t, std::span<const double> numbers,
                     std::span<const std::string_view> texts, std::string* out) const;

 private:
  std::string topic_, schema_name_;
  std::vector<LiveField> fields_;
  std::vector<int> number_fields_, text_fields_;  ///< indices into fields_
  int num_numbers_ = 0, num_texts_ = 0;
};

/// Appends `v` in the shortest form that reads back to the same double ("null" if not finite).
void AppendJsonNumber(double v, std::string* out);
/// Appends `s` as a JSON string literal (quoted, escaped).
void AppendJsonString(std::string_view s, std::string* out);

}  // namespace forcesync::live
