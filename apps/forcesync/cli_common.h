#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace forcesync::cli {

/// Exit statuses of the forcesync tool (docs/cli.md).
inline constexpr int kExitOk = 0;  ///< success (paper: every run completed)
inline constexpr int kExitRunFailed =
    1;                                ///< a run stopped early, or its results could not be written
inline constexpr int kExitUsage = 2;  ///< bad flags, keys, values, config file or output directory

/// A problem found before anything is written: a bad flag, key or value, an unreadable or invalid
/// config file, an output directory that cannot be created or written. Exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `text` on one line: newlines and tabs become spaces, runs of spaces collapse, ends are trimmed.
std::string OneLine(std::string_view text);

/// Prints "forcesync: error: <message>" (one line) on stderr.
void PrintError(std::string_view message);

}  // namespace forcesync::cli
