#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace forcesync::study {

/// The output directory of one `simulate`, `paper`, `linearize` or `hardware` run (a dry run
/// too), kept complete and never stale.
///
/// Prepare() runs after every other check and before the run: it refuses a path with a control
/// character (a newline cannot reach gnuplot or most tools intact), creates the directory with its
/// parents, probes that files can be created in it, and reads what a previous run left there —
/// the `files` of its summary.json (and of a hardware dry run's preflight.json), if forcesync
/// wrote them. The run records each file it writes (Wrote). RemoveStale(), called right before
/// the new summary.json (or preflight.json) is committed, removes the previous run's files that
/// this run did not rewrite (an impedance run after an adaptive one removes estimates.png, a
/// --no-plots run the plots, a dry run the previous run's trajectory and summary), the
/// subdirectories that held only those, and the temporary files of our atomic writes whose
/// writing process is gone ("<name>.tmp.<pid>.<n>", and the fixed "trajectory.csv.tmp" of
/// forcesync 0.1). Nothing else is ever removed: a file the previous summary does not list is not
/// ours, and stays. Paths in a summary that leave the directory ("..", absolute) are ignored.
class OutputDirectory {
 public:
  /// Throws UsageError naming the path and the cause.
  static OutputDirectory Prepare(const std::filesystem::path& dir);

  const std::filesystem::path& path() const { return dir_; }
  /// `relative` (e.g. "trajectory.csv", "figures/fig04.png") was written by this run.
  void Wrote(const std::string& relative);
  const std::vector<std::string>& written() const { return written_; }
  /// The previous run's files (relative paths, as its summary listed them).
  const std::vector<std::string>& previous() const { return previous_; }
  /// Removes what the class comment says; returns the relative paths removed. Never throws:
  /// a file that cannot be removed is left (and not returned).
  std::vector<std::string> RemoveStale();

 private:
  std::filesystem::path dir_;
  std::vector<std::string> previous_;
  std::vector<std::string> written_;
};

}  // namespace forcesync::study
