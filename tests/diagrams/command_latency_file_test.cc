#include "diagrams/command_latency_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "tests/support/test_directory.h"

namespace forcesync::diagrams {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

class CommandLatencyFileTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_.path() / name).string();
    std::ofstream(path) << text;
    return path;
  }
  forcesync::test::TestDirectory dir_{"command_latency_file_test"};
};

TEST_F(CommandLatencyFileTest, ReadsTheCommandColumnOfAHardwareRunsLatencyCsvInSeconds) {
  const std::string path =
      Write("latency.csv", "tick,wake_up_us,compute_us,command_us\n0,12.5,30,250\n1,9,31,1200\r\n");
  const std::vector<double> l = ReadCommandLatencies("timing.from", path);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_DOUBLE_EQ(l[0], 250e-6);
  EXPECT_DOUBLE_EQ(l[1], 1.2e-3);
}

TEST_F(CommandLatencyFileTest, RefusesWhatIsNotALatencyCsvNamingTheKeyFileAndLine) {
  struct Case {
    std::string text, expected;
  };
  for (const Case& c :
       {Case{"", "empty; expected a header"},
        Case{"tick,x\n0,1\n", "line 1: no column 'command_us'"},
        Case{"tick,command_us\n", "no ticks after the header"},
        Case{"tick,command_us\n0,abc\n", "line 2: command_us: 'abc' is not a number"},
        Case{"tick,command_us\n0,5\n1\n", "line 3: command_us is missing"},
        Case{"tick,command_us\n0,-3\n", "line 2: command_us = -3 is out of range"},
        Case{"tick,command_us\n0,inf\n", "line 2: command_us"}}) {
    SCOPED_TRACE(c.text);
    const std::string path = Write("bad.csv", c.text);
    EXPECT_THAT([&] { ReadCommandLatencies("timing.from", path); },
                testing::ThrowsMessage<std::invalid_argument>(
                    AllOf(HasSubstr("timing.from = " + path + ": "), HasSubstr(c.expected))));
  }
  EXPECT_THAT([&] { ReadCommandLatencies("timing.from", dir_.path().string()); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("not a regular file")));
}

}  // namespace
}  // namespace forcesync::diagrams
