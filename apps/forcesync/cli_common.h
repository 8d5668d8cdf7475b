#pragma once

#include <string>
#include <string_view>

#include "study/usage_error.h"

namespace forcesync::cli {

/// Exit statuses of the forcesync tool (docs/cli.md).
inline constexpr int kExitOk = 0;  ///< success (paper: every run completed)
inline constexpr int kExitRunFailed =
    1;                                ///< a run stopped early, or its results could not be written
inline constexpr int kExitUsage = 2;  ///< bad flags, keys, values, config file or output directory

/// `text` on one line: newlines and tabs become spaces, runs of spaces collapse, ends are trimmed.
std::string OneLine(std::string_view text);

/// Prints "forcesync: error: <message>" (one line) on stderr.
void PrintError(std::string_view message);

/// Prints a live server's start message (where it listens) on stderr, even with --quiet.
void PrintLive(const std::string& message);

/// The help of --rig: every registered rig with its description, the arm the default.
std::string RigFlagHelp();
/// The help of --controller: impedance and every registered intention law.
std::string ControllerFlagHelp();

}  // namespace forcesync::cli
