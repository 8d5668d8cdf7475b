#include "plants/csv_intention_source.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/test_directory.h"

namespace forcesync::plants {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

class CsvIntentionSourceTest : public ::testing::Test {
 protected:
  /// Writes `content` to the file `name` in the test's own directory and returns its path.
  std::string WriteFile(const std::string& name, const std::string& content) const {
    const auto path = scratch_.path() / name;
    std::ofstream(path) << content;
    return path.string();
  }

 private:
  forcesync::test::TestDirectory scratch_{"forcesync_csv_test"};
};

std::string ErrorOf(const std::string& path) {
  try {
    CsvIntentionSource("xh", path);
  } catch (const systems::ParameterError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_F(CsvIntentionSourceTest, InterpolatesLinearlyAndHoldsTheEnds) {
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
}

TEST_F(CsvIntentionSourceTest, MissingFileNamesTheFile) {
  EXPECT_THAT(ErrorOf("/nonexistent/dir/intention.csv"),
              AllOf(HasSubstr("CsvIntentionSource 'xh'"),
                    HasSubstr("/nonexistent/dir/intention.csv"), HasSubstr("cannot be opened")));
}

TEST_F(CsvIntentionSourceTest, BadHeaderNamesFileAndLine) {
  const std::string path = WriteFile("header.csv", "\ntime,x\n0,0.2\n");
  EXPECT_THAT(ErrorOf(path), AllOf(HasSubstr(path), HasSubstr("line 2"), HasSubstr("bad header"),
                                   HasSubstr("'time,x'"), HasSubstr("t,x_h")));
}

TEST_F(CsvIntentionSourceTest, NonIncreasingTimeNamesFileAndLine) {
  const std::string path = WriteFile("order.csv", "t,x_h\n0,0.2\n1,0.3\n1,0.4\n");
  EXPECT_THAT(ErrorOf(path), AllOf(HasSubstr(path), HasSubstr("line 4"),
                                   HasSubstr("strictly increasing"), HasSubstr("t = 1")));
}

TEST_F(CsvIntentionSourceTest, MalformedRowsAndEmptyFiles) {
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
}

}  // namespace
}  // namespace forcesync::plants
