#include "analysis/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "tests/support/test_directory.h"

namespace forcesync::analysis {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(AtomicFileTest, WritesReplacesAndCleansUp) {
  const forcesync::test::TestDirectory scratch("forcesync-atomic-test");
  const fs::path& dir = scratch.path();
  const fs::path path = dir / "a.txt";
  AtomicFile::Write(path, "first");
  AtomicFile::Write(path, "second");
  std::ifstream in(path);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()),
            "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  // Usual permissions (not mkstemp's 0600).
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);
  try {
    AtomicFile::Write(dir, "x", "Test");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("Test: cannot write '" + dir.string() + "'"));
  }
}

}  // namespace
}  // namespace forcesync::analysis
