#pragma once

// A fresh directory for one test's files (tests/support/test_directory.cc).

#include <filesystem>
#include <string_view>
#include <vector>

namespace forcesync::test {

/// A new, empty directory under the system's temporary directory, made by mkdtemp from
/// `prefix` + ".XXXXXX" (unique even across the parallel processes ctest runs and across repeats
/// of a test). Removed with everything in it when the object goes — unless the current test has
/// failed, then kept and named on stdout ("[ kept     ] path") so that its files can be read.
/// Throws std::runtime_error (naming the path and the reason) if the directory cannot be made.
/// (analysis::ScratchDirectory is the library's, for gnuplot's data and scripts, always removed;
/// this one keeps what a failed test wrote.)
class TestDirectory {
 public:
  explicit TestDirectory(std::string_view prefix);
  ~TestDirectory();
  TestDirectory(const TestDirectory&) = delete;
  TestDirectory& operator=(const TestDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// The names of what `dir` holds (not recursive), in directory order: for checking that a write
/// left exactly its files and no temporary.
std::vector<std::filesystem::path> EntryNames(const std::filesystem::path& dir);

}  // namespace forcesync::test
