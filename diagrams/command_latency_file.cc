#include "diagrams/command_latency_file.h"

#include <optional>
#include <stdexcept>

#include "config/csv_rows.h"
#include "config/value_text.h"

namespace forcesync::diagrams {

std::vector<double> ReadCommandLatencies(const std::string& key, const std::string& path) {
  constexpr long kMaxRows = 10'000'000;
  const std::string who = key + " = " + path + ": ";
  std::optional<config::CsvRows> rows;
  try {
    rows.emplace(path);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(who + e.what() +
                                " (a latency.csv of forcesync hardware, at most 1e7 ticks)");
  }
  auto next = [&] {
    try {
      return rows->Next();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(who + e.what());
    }
  };
  if (!next()) throw std::invalid_argument(who + "empty; expected a header");
  int column = -1;
  for (size_t i = 0; i < rows->fields().size(); ++i)
    if (rows->fields()[i] == "command_us") column = static_cast<int>(i);
  if (column < 0)
    throw std::invalid_argument(who + "line " + std::to_string(rows->line()) +
                                ": no column 'command_us' (the header of "
                                "forcesync hardware's latency.csv is "
                                "tick,wake_up_us,compute_us,command_us)");
  std::vector<double> latencies;
  while (next()) {
    if (static_cast<long>(latencies.size()) >= kMaxRows)
      throw std::invalid_argument(who + "more than 1e7 ticks");
    const std::vector<std::string_view>& fields = rows->fields();
    const std::string where = who + "line " + std::to_string(rows->line()) + ": command_us";
    if (static_cast<int>(fields.size()) <= column)
      throw std::invalid_argument(where + " is missing");
    const double us = config::ParseFiniteNumber(where, fields[column]);
    if (us < 0)
      throw std::invalid_argument(where + " = " + std::string(fields[column]) +
                                  " is out of range; allowed: >= 0 us");
    latencies.push_back(us * 1e-6);
  }
  if (latencies.empty()) throw std::invalid_argument(who + "no ticks after the header");
  return latencies;
}

}  // namespace forcesync::diagrams
