#pragma once

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "study/sweep_row.h"

namespace forcesync::study {

/// What reading the journals of a directory found besides the rows.
struct JournalReadReport {
  long files = 0;
  long rows = 0;        ///< valid rows read (duplicates included)
  long torn_lines = 0;  ///< a last line without its newline, or a line whose checksum fails
  long duplicates = 0;  ///< the same run in two lines (identical: kept once)
  long conflicts = 0;   ///< the same run with different content (the first is kept)
};

/// The incremental, crash-safe record of a sweep's finished runs: an append-only CSV file, one
/// line per run as it finishes, each line "<row CSV>,<CRC-32 of the row CSV, 8 hex digits>\n"
/// written with a single write(2) (no buffering: a killed process loses no finished run). The
/// first line is "# forcesync sweep journal plan=<fingerprint> columns=<n>".
///
/// A partial line is detected by its missing newline or its checksum, and ignored: the run it
/// held is simply run again on --resume. (Before appending to a file whose last line is torn the
/// journal ends that line with a mark that no checksum field has, so the fragment stays an
/// invalid line of its own — even one that lacked only its newline.)
///
/// One process writes one journal (DIR/journal/shard-i-of-N.csv), locked with flock(2) so that a
/// second process cannot write it at the same time. Append() is thread-safe.
class SweepJournal {
 public:
  /// Opens or creates `file`. Throws UsageError if it is locked by another process, if its header
  /// names another plan, or if it cannot be created (naming the path and the cause).
  SweepJournal(const std::filesystem::path& file, const std::string& fingerprint, size_t columns);
  ~SweepJournal();
  SweepJournal(const SweepJournal&) = delete;
  SweepJournal& operator=(const SweepJournal&) = delete;

  /// Appends one row; throws std::runtime_error naming the file if the write fails.
  void Append(const SweepRow& row);
  const std::filesystem::path& path() const { return path_; }

  /// The journal line of a row (with its checksum and newline).
  static std::string Line(const SweepRow& row);
  /// The rows of every journal in `journal_dir` written for `fingerprint` with `columns` fields,
  /// sorted by index, one per run (index < total). Journals of other plans are skipped (counted
  /// nowhere: SweepDirectory refuses a directory of another plan before it gets here).
  /// With `verdict_column`, a line whose checksum holds but whose field there is not a verdict
  /// (ParseVerdict: a forged line, or one of another version) is counted as torn: its run is run
  /// again on --resume, as a cut-off line's is.
  static std::vector<SweepRow> ReadAll(const std::filesystem::path& journal_dir,
                                       const std::string& fingerprint, size_t columns, long total,
                                       JournalReadReport* report = nullptr,
                                       std::optional<size_t> verdict_column = std::nullopt);
  /// Parses journal text (the content of one file) into `rows`; used by ReadAll and by MPI ranks
  /// that send their lines to rank 0.
  static void ParseText(const std::string& text, const std::string& fingerprint, size_t columns,
                        long total, std::vector<SweepRow>* rows, JournalReadReport* report,
                        std::optional<size_t> verdict_column = std::nullopt);
  /// Sorts `rows` by index and keeps one per run.
  static std::vector<SweepRow> Merge(std::vector<SweepRow> rows, JournalReadReport* report);

  /// CRC-32 (IEEE 802.3, reflected, as zlib's crc32).
  static unsigned Crc32(const std::string& text);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::mutex mutex_;
};

}  // namespace forcesync::study
