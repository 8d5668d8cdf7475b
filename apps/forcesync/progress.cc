#include "apps/forcesync/progress.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>

namespace forcesync::cli {

Progress::Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() { EndLine(); }

void Progress::EndLine() {
  if (open_line_) {
    std::fputc('\n', stderr);
    std::fflush(stderr);
    open_line_ = false;
  }
}

void Progress::Info(const std::string& line) {
  if (quiet_) return;
  EndLine();
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

diagrams::ProgressCallback Progress::Callback(std::string prefix) {
  if (quiet_) return {};
  return [this, prefix = std::move(prefix)](double t, double t_final) {
    if (tty_) {
      std::fprintf(stderr, "\r%st = %.0f / %g s\x1b[K", prefix.c_str(), std::floor(t), t_final);
      open_line_ = true;
    } else {
      const double now =
          std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
              .count();
      if (now - last_line_ < 1.0) return;
      last_line_ = now;
      std::fprintf(stderr, "%st = %.0f / %g s\n", prefix.c_str(), std::floor(t), t_final);
    }
    std::fflush(stderr);
  };
}

}  // namespace forcesync::cli
