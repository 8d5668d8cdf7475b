#include "plants/csv_intention_source.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace forcesync::plants {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

/// Writes `content` to a fresh file in the temp directory and returns its path.
std::string WriteFile(const std::string& name, const std::string& content) {
  const auto path = std::filesystem::temp_directory_path() / ("forcesync_csv_test_" + name);
  std::ofstream(path) << content;
  return path.string();
}

std::string ErrorOf(const std::string& path) {
  try {
    CsvIntentionSource("xh", path);
  } catch (const systems::ParameterError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CsvIntentionSourceTest, InterpolatesLinearlyAndHoldsTheEnds) {
  const std::string path = WriteFile("ok.csv", "t, x_h\r\n0,0.2\n\n1.0 , 0.3\n3,0.1\n");
  CsvIntentionSource src("xh", path);
  ASSERT_EQ(src.times().size(), 3u);
  EXPECT_EQ(src.ValueAt(-1.0), 0.2);
  EXPECT_EQ(src.ValueAt(0.0), 0.2);
  EXPECT_NEAR(src.ValueAt(0.25), 0.225, 1e-15);
  EXPECT_NEAR(src.ValueAt(2.0), 0.2, 1e-15);
  EXPECT_EQ(src.ValueAt(3.0), 0.1);
  EXPECT_EQ(src.ValueAt(10.0), 0.1);
  auto c = src.CreateDefaultContext();
  c->SetTime(0.5);
  c->EvalOutputs();
  EXPECT_NEAR(c->GetOutput(src.get_output()), 0.25, 1e-15);
  std::remove(path.c_str());
}

TEST(CsvIntentionSourceTest, MissingFileNamesTheFile) {
  EXPECT_THAT(ErrorOf("/nonexistent/dir/intention.csv"),
              AllOf(HasSubstr("CsvIntentionSource 'xh'"),
                    HasSubstr("/nonexistent/dir/intention.csv"), HasSubstr("cannot be opened")));
}

TEST(CsvIntentionSourceTest, BadHeaderNamesFileAndLine) {
  const std::string path = WriteFile("header.csv", "\ntime,x\n0,0.2\n");
  EXPECT_THAT(ErrorOf(path), AllOf(HasSubstr(path), HasSubstr("line 2"), HasSubstr("bad header"),
                                   HasSubstr("'time,x'"), HasSubstr("t,x_h")));
  std::remove(path.c_str());
}

TEST(CsvIntentionSourceTest, NonIncreasingTimeNamesFileAndLine) {
  const std::string path = WriteFile("order.csv", "t,x_h\n0,0.2\n1,0.3\n1,0.4\n");
  EXPECT_THAT(ErrorOf(path), AllOf(HasSubstr(path), HasSubstr("line 4"),
                                   HasSubstr("strictly increasing"), HasSubstr("t = 1")));
  std::remove(path.c_str());
}

TEST(CsvIntentionSourceTest, MalformedRowsAndEmptyFiles) {
  std::string path = WriteFile("row.csv", "t,x_h\n0,0.2\n0.5;0.3\n");
  EXPECT_THAT(ErrorOf(path), AllOf(HasSubstr("line 3"), HasSubstr("two numbers")));
  path = WriteFile("row2.csv", "t,x_h\n0,0.2abc\n");
  EXPECT_THAT(ErrorOf(path), AllOf(HasSubstr("line 2"), HasSubstr("two numbers")));
  path = WriteFile("nan.csv", "t,x_h\n0,nan\n");
  EXPECT_THAT(ErrorOf(path), AllOf(HasSubstr("line 2"), HasSubstr("finite")));
  path = WriteFile("norows.csv", "t,x_h\n");
  EXPECT_THAT(ErrorOf(path), HasSubstr("no rows"));
  path = WriteFile("empty.csv", "");
  EXPECT_THAT(ErrorOf(path), HasSubstr("empty"));
  for (const char* n : {"row.csv", "row2.csv", "nan.csv", "norows.csv", "empty.csv"})
    std::remove((std::filesystem::temp_directory_path() / ("forcesync_csv_test_" + std::string(n)))
                    .c_str());
}

}  // namespace
}  // namespace forcesync::plants
