#pragma once

// A `forcesync emulate …` process for tests that drive the rig emulator as a user does: a real
// process (posix_spawn), its stdout read through a pipe until it prints "ready" (its endpoints),
// its stderr in a file, its JSON-lines log (--log) read back as JSON. Used by
// tests/emulation/cli (a test master against it) and tests/apps (`forcesync hardware` against
// it).

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/free_udp_port.h"  // the ports the tests give the emulator

namespace forcesync::test {

/// One spawned process of the forcesync executable (`binary subcommand args…`) with its stdout
/// on a pipe and its stderr in `dir`/`stderr_name`; killed (SIGKILL) on destruction if it has
/// not ended.
class ForcesyncProcess {
 public:
  ForcesyncProcess(const std::string& binary, const std::string& subcommand,
                   std::vector<std::string> args, const std::filesystem::path& stderr_file);
  ~ForcesyncProcess();
  ForcesyncProcess(const ForcesyncProcess&) = delete;
  ForcesyncProcess& operator=(const ForcesyncProcess&) = delete;

  /// Sends `signal` and waits (bounded: 15 s, then SIGKILL) for the exit status.
  int Stop(int signal);
  /// Sends `signal` and returns at once (SIGSTOP, SIGCONT).
  void Signal(int signal) const;
  /// Waits for the process to end by itself (bounded); its exit status, 1000 + signal if a
  /// signal ended it, or -1 if it had to be killed (also an ADD_FAILURE).
  int Wait(std::chrono::seconds timeout);
  std::string Stderr() const;
  pid_t pid() const { return pid_; }

 protected:
  int stdout_fd() const { return stdout_; }

 private:
  std::filesystem::path err_;
  pid_t pid_ = -1;
  int status_ = -1;
  int stdout_ = -1;
};

/// `forcesync emulate args…` with its endpoints and its JSON-lines log.
class EmulateProcess : public ForcesyncProcess {
 public:
  /// Starts `binary emulate args…` with stderr in dir/stderr; the log is expected at
  /// dir/emulate.jsonl (pass `--log` with that path in `args`).
  EmulateProcess(const std::string& binary, const std::filesystem::path& dir,
                 std::vector<std::string> args);

  /// Reads stdout until "ready" (or EOF, or 20 s) and keeps the endpoints it printed. False if
  /// it never got ready.
  bool WaitReady();

  /// Every line of the JSON-lines log; a line that is not JSON is an ADD_FAILURE.
  std::vector<nlohmann::json> Log() const;
  /// The log's lines of one source and kind ("epos2", "master-heartbeat-lost").
  std::vector<nlohmann::json> Log(const std::string& src, const std::string& kind) const;

  const std::filesystem::path& log_path() const { return log_; }
  const std::string& stdout_text() const { return stdout_text_; }
  const std::string& slcan() const { return slcan_; }            ///< "/dev/pts/N"
  const std::string& cannelloni() const { return cannelloni_; }  ///< "127.0.0.1:PORT"
  std::uint16_t netft_port() const;

 private:
  std::filesystem::path log_;
  std::string stdout_text_, slcan_, cannelloni_, netft_;
};

/// A forcesync process run to its end: its exit status (1000 + signal if one ended it, -1 if
/// it could not be started), stdout and stderr.
struct ProcessOutcome {
  int status = -1;
  std::string out, err;
};

/// Runs `binary args…` to its end with stdout and stderr in `dir`/stdout and `dir`/stderr.
ProcessOutcome RunToEnd(const std::string& binary, const std::vector<std::string>& args,
                        const std::filesystem::path& dir);

/// Reads a whole file ("" if it cannot be read).
std::string ReadWholeFile(const std::filesystem::path& path);

/// A JSON file (summary.json, preflight.json) parsed; an empty object and an ADD_FAILURE naming
/// the file if it cannot be.
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

/// `binary args…` as the null-terminated argv of posix_spawn / execv (the strings held here).
class ArgumentVector {
 public:
  ArgumentVector(const std::string& binary, const std::vector<std::string>& args);
  char** data() { return pointers_.data(); }

 private:
  std::vector<std::string> strings_;
  std::vector<char*> pointers_;
};

}  // namespace forcesync::test
