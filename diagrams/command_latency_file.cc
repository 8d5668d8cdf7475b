#include "diagrams/command_latency_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "config/value_text.h"

namespace forcesync::diagrams {
namespace {

constexpr long kMaxRows = 10'000'000;
constexpr std::uintmax_t kMaxBytes = 256ull << 20;

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream s(line);
  std::string field;
  while (std::getline(s, field, ',')) fields.push_back(field);
  return fields;
}

}  // namespace

std::vector<double> ReadCommandLatencies(const std::string& key, const std::string& path) {
  const std::string who = key + " = " + path + ": ";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::invalid_argument(who + "not a regular file (a latency.csv of forcesync hardware)");
  if (std::filesystem::file_size(path, ec) > kMaxBytes)
    throw std::invalid_argument(who + "larger than 256 MiB; allowed: at most 1e7 ticks");
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(who + "cannot be read");
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(who + "empty; expected a header");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = SplitFields(line);
  int column = -1;
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == "command_us") column = static_cast<int>(i);
  if (column < 0)
    throw std::invalid_argument(who +
                                "line 1: no column 'command_us' (the header of "
                                "forcesync hardware's latency.csv is "
                                "tick,wake_up_us,compute_us,command_us)");
  std::vector<double> latencies;
  long number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (static_cast<long>(latencies.size()) >= kMaxRows)
      throw std::invalid_argument(who + "more than 1e7 ticks");
    const std::vector<std::string> fields = SplitFields(line);
    const std::string where = who + "line " + std::to_string(number) + ": command_us";
    if (static_cast<int>(fields.size()) <= column)
      throw std::invalid_argument(where + " is missing");
    const double us = config::ParseFiniteNumber(where, fields[column]);
    if (us < 0)
      throw std::invalid_argument(where + " = " + fields[column] +
                                  " is out of range; allowed: >= 0 us");
    latencies.push_back(us * 1e-6);
  }
  if (latencies.empty()) throw std::invalid_argument(who + "no ticks after the header");
  return latencies;
}

}  // namespace forcesync::diagrams
