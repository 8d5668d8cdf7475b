#include "tests/support/test_directory.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace forcesync::test {

namespace fs = std::filesystem;

TestDirectory::TestDirectory(std::string_view prefix) {
  std::string pattern = (fs::temp_directory_path() / (std::string(prefix) + ".XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw std::runtime_error("TestDirectory: cannot make " + pattern + ": " + std::strerror(errno));
  path_ = pattern;
}

TestDirectory::~TestDirectory() {
  if (::testing::Test::HasFailure()) {
    std::cout << "[ kept     ] " << path_.string() << "\n";
    return;
  }
  std::error_code ignored;  // a destructor must not throw; a leftover directory is harmless
  fs::remove_all(path_, ignored);
}

std::vector<fs::path> EntryNames(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename());
  return out;
}

}  // namespace forcesync::test
