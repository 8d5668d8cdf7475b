#pragma once

#include <string>

#include "diagrams/paper_case.h"

namespace forcesync::cli {

/// Progress and information lines on stderr, silenced by --quiet (errors are printed regardless,
/// with PrintError). When stderr is a terminal, the simulated-time updates of a run overwrite one
/// line ("\r"); otherwise they are printed one line per simulated second.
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
};

}  // namespace forcesync::cli
