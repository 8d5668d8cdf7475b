#pragma once

#include <string>

#include "diagrams/progress_callback.h"

namespace forcesync::cli {

/// Progress and information lines on stderr, silenced by --quiet (errors are printed regardless,
/// with PrintError). When stderr is a terminal, the simulated-time updates of a run overwrite one
/// line ("\r"); otherwise a line is printed at most once per second of wall time (so a log of a
/// `paper` run stays short).
class Progress {
 public:
  explicit Progress(bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  bool quiet() const { return quiet_; }
  /// Prints one line (ending an open "\r" line first).
  void Info(const std::string& line);
  /// A RunPaperCase callback printing "<prefix>t = 12 / 20 s".
  diagrams::ProgressCallback Callback(std::string prefix);
  /// Ends an open "\r" line.
  void EndLine();

 private:
  bool quiet_;
  bool tty_;
  bool open_line_ = false;
  double last_line_ = -1e9;  ///< [s] steady clock of the last non-tty progress line
};

}  // namespace forcesync::cli
