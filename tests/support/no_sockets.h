#pragma once

// Runs code, or a program, in a child process that cannot make a socket: a seccomp filter kills
// the process at its first socket(2). For tests of refusals that must come before anything is
// opened (an address that cannot be the device's: nothing may even be tried towards it), so that
// "no socket was opened" is asserted, not assumed (tests/support/no_sockets.cc).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tests/support/emulate_process.h"

namespace forcesync::test {

/// The status of a child that ran `body` (its return value as exit status), 1000 + the signal
/// if one ended it (1000 + SIGSYS: it called socket()), or -1 if it could not be started.
int RunWithoutSockets(const std::function<int()>& body);

/// RunToEnd (tests/support/emulate_process.h) with the same filter in the child before it runs
/// `binary`: status 1000 + SIGSYS if the program called socket().
ProcessOutcome RunToEndWithoutSockets(const std::string& binary,
                                      const std::vector<std::string>& args,
                                      const std::filesystem::path& dir);

}  // namespace forcesync::test
