#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace forcesync::analysis {

/// Writes files so that a reader never sees half of one: the content goes to a temporary file in
/// the same directory ("<path>.tmp.<pid>.<n>", created exclusively with the usual 0666 & ~umask
/// mode), which is then renamed over `path` (atomic on POSIX file systems). On any failure the
/// temporary file is removed, `path` is left as it was, and std::runtime_error names `path` and the
/// cause.
class AtomicFile {
 public:
  /// Writes `content` to `path` atomically. `what` prefixes the error message (e.g.
  /// "MarkdownReport").
  static void Write(const std::filesystem::path& path, std::string_view content,
                    std::string_view what = "AtomicFile");

  /// Creates an empty, unique temporary file beside `path` (for a writer that is not this process,
  /// e.g. gnuplot) and returns its name. Throws std::runtime_error naming `path` if the directory
  /// cannot be written.
  static std::filesystem::path CreateTemporaryBeside(const std::filesystem::path& path,
                                                     std::string_view what = "AtomicFile");

  /// Renames `temporary` over `path`; on failure removes `temporary` and throws naming `path`.
  static void Commit(const std::filesystem::path& temporary, const std::filesystem::path& path,
                     std::string_view what = "AtomicFile");

  /// Writes several files all or nothing: a temporary beside each of `paths` first (so that an
  /// unwritable one fails before any work, named), then `write(temporaries)` fills them (same
  /// order as `paths`), then each is renamed over its path. If `write` throws, every temporary
  /// is removed, no path changes, and the exception propagates. For batches of figures whose
  /// writer makes them together (one gnuplot run, one raster reused).
  static void WriteAll(
      const std::vector<std::filesystem::path>& paths,
      const std::function<void(const std::vector<std::filesystem::path>& temporaries)>& write,
      std::string_view what = "AtomicFile");
};

}  // namespace forcesync::analysis
