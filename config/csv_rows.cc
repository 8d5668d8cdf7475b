#include "config/csv_rows.h"

#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <system_error>

namespace forcesync::config {
namespace {

std::string_view Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

CsvRows::CsvRows(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::invalid_argument(std::filesystem::exists(path, ec)
                                    ? "not a regular file"
                                    : "not a regular file (no such file)");
  if (std::filesystem::file_size(path, ec) > max_bytes)
    throw std::invalid_argument("larger than " + std::to_string(max_bytes >> 20) + " MiB");
  in_.open(path);
  if (!in_) throw std::invalid_argument("cannot be read");
}

bool CsvRows::Next() {
  while (std::getline(in_, buffer_)) {
    ++line_;
    text_ = Trim(buffer_);
    if (text_.empty()) continue;
    fields_.clear();
    std::string_view rest = text_;
    for (;;) {
      const auto comma = rest.find(',');
      fields_.push_back(Trim(rest.substr(0, comma)));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    return true;
  }
  if (in_.bad()) throw std::invalid_argument("could not be read");
  return false;
}

std::optional<double> AnyNumberIn(std::string_view text) {
  if (text.empty()) return std::nullopt;
  const std::string s(text);  // strtod needs a terminated string; fields are short
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE) return std::nullopt;
  return v;
}

}  // namespace forcesync::config
