#pragma once

#include <string>
#include <vector>

namespace forcesync::diagrams {

/// The per-tick command latencies [s] of a `forcesync hardware` run's latency.csv (header
/// `tick,wake_up_us,compute_us,command_us`; the `command_us` column, in tick order, µs → s), for
/// the timing model's timing.from. At most 1e7 rows and 256 MiB. Throws std::invalid_argument
/// naming the key, the file, the line and what is wrong (unreadable, no command_us column, a field
/// that is not a finite number, a negative latency, no rows, too large).
std::vector<double> ReadCommandLatencies(const std::string& key, const std::string& path);

}  // namespace forcesync::diagrams
