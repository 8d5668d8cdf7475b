#include "analysis/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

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

namespace {
std::string Contents(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
}  // namespace

TEST(AtomicFileTest, WriteAllCommitsEveryFileOrNone) {
  const forcesync::test::TestDirectory scratch("forcesync-atomic-all-test");
  const fs::path& dir = scratch.path();
  const std::vector<fs::path> paths{dir / "a.png", dir / "b.png"};
  AtomicFile::Write(paths[0], "old a");
  // The writer fills the temporaries it is given, in the order of the paths.
  AtomicFile::WriteAll(paths, [](const std::vector<fs::path>& temporaries) {
    ASSERT_EQ(temporaries.size(), 2u);
    std::ofstream(temporaries[0]) << "new a";
    std::ofstream(temporaries[1]) << "new b";
  });
  EXPECT_EQ(Contents(paths[0]), "new a");
  EXPECT_EQ(Contents(paths[1]), "new b");
  EXPECT_EQ(forcesync::test::EntryNames(dir).size(), 2u);
  // A writer that fails half-way: nothing replaced, no temporary left, its exception through.
  EXPECT_THROW(AtomicFile::WriteAll(paths,
                                    [](const std::vector<fs::path>& temporaries) {
                                      std::ofstream(temporaries[0]) << "newer a";
                                      throw std::runtime_error("the second figure failed");
                                    }),
               std::runtime_error);
  EXPECT_EQ(Contents(paths[0]), "new a");
  EXPECT_EQ(Contents(paths[1]), "new b");
  EXPECT_EQ(forcesync::test::EntryNames(dir).size(), 2u);
  // An unwritable path fails before the writer runs, naming it, and leaves nothing.
  bool wrote = false;
  try {
    AtomicFile::WriteAll(
        {dir / "c.png", dir / "missing" / "d.png"},
        [&](const std::vector<fs::path>&) { wrote = true; }, "Test");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir / "missing" / "d.png").string()));
  }
  EXPECT_FALSE(wrote);
  EXPECT_EQ(forcesync::test::EntryNames(dir).size(), 2u);
}

}  // namespace
}  // namespace forcesync::analysis
