#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace forcesync::config {

/// The lines of a CSV file as fields: what every reader of the project's numeric CSV files
/// starts from (a `forcesync hardware` latency.csv, a trajectory.csv, an intention file). A
/// regular file only (a FIFO or a device is refused before it is read), at most `max_bytes`; LF or
/// CR LF line ends; blank lines skipped; each field trimmed of spaces and tabs; no quoting (the
/// files hold numbers and plain column names).
///
///   CsvRows rows(path);
///   if (!rows.Next()) …empty…;            // the header
///   while (rows.Next()) use(rows.line(), rows.fields());
class CsvRows {
 public:
  static constexpr std::uintmax_t kDefaultMaxBytes = 256ull << 20;

  /// Throws std::invalid_argument with the reason alone ("not a regular file", "larger than 256
  /// MiB", "cannot be read"): the caller says which file and what it was for.
  explicit CsvRows(const std::filesystem::path& path, std::uintmax_t max_bytes = kDefaultMaxBytes);

  /// Reads the next non-blank line; false at the end of the file. Throws std::invalid_argument
  /// ("could not be read") if the stream fails otherwise.
  bool Next();
  /// The line's fields, trimmed (views into the line: valid until the next Next()).
  const std::vector<std::string_view>& fields() const { return fields_; }
  /// The line's number in the file, from 1.
  long line() const { return line_; }
  /// The whole line, trimmed.
  std::string_view text() const { return text_; }

 private:
  std::ifstream in_;
  std::string buffer_;
  std::string_view text_;
  std::vector<std::string_view> fields_;
  long line_ = 0;
};

/// `text` as a double if the whole of it is one number, finite or not ("inf", "nan" too);
/// nullopt otherwise. (NumberIn in value_text.h takes finite ones only.)
std::optional<double> AnyNumberIn(std::string_view text);

}  // namespace forcesync::config
