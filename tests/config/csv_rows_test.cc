#include "config/csv_rows.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "tests/support/test_directory.h"

namespace forcesync::config {
namespace {

TEST(CsvRowsTest, FieldsAreTrimmedBlankLinesSkippedAndCrLfAccepted) {
  const test::TestDirectory dir("csv_rows");
  const auto path = dir.path() / "a.csv";
  std::ofstream(path) << "t, theta ,tau\r\n\n  \n1,2.5, -3\r\n4,,nan\n";
  CsvRows rows(path);
  ASSERT_TRUE(rows.Next());
  EXPECT_EQ(rows.line(), 1);
  ASSERT_EQ(rows.fields().size(), 3u);
  EXPECT_EQ(rows.fields()[1], "theta");
  ASSERT_TRUE(rows.Next());
  EXPECT_EQ(rows.line(), 4);  // lines 2 and 3 are blank
  EXPECT_EQ(rows.text(), "1,2.5, -3");
  EXPECT_EQ(rows.fields()[2], "-3");
  ASSERT_TRUE(rows.Next());
  EXPECT_EQ(rows.line(), 5);
  ASSERT_EQ(rows.fields().size(), 3u);
  EXPECT_EQ(rows.fields()[1], "");  // an empty field is a field
  EXPECT_FALSE(rows.Next());
}

TEST(CsvRowsTest, WhatIsNotARegularReadableFileIsRefusedBeforeReading) {
  const test::TestDirectory dir("csv_rows_refused");
  try {
    CsvRows rows(dir.path() / "missing.csv");
    ADD_FAILURE() << "a missing file was opened";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "not a regular file (no such file)");
  }
  try {
    CsvRows rows(dir.path());  // a directory
    ADD_FAILURE() << "a directory was opened";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "not a regular file");
  }
  const auto big = dir.path() / "big.csv";
  std::ofstream(big) << std::string(3u << 20, '1');
  try {
    CsvRows rows(big, 2u << 20);
    ADD_FAILURE() << "a file over the limit was opened";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "larger than 2 MiB");
  }
}

TEST(CsvRowsTest, AnyNumberInTakesWholeNumbersFiniteOrNot) {
  EXPECT_EQ(AnyNumberIn("2.5e-3"), 2.5e-3);
  EXPECT_EQ(AnyNumberIn("-7"), -7.0);
  EXPECT_TRUE(std::isinf(*AnyNumberIn("inf")));
  EXPECT_TRUE(std::isnan(*AnyNumberIn("nan")));
  EXPECT_FALSE(AnyNumberIn(""));
  EXPECT_FALSE(AnyNumberIn("1.5x"));
  EXPECT_FALSE(AnyNumberIn("1e999"));  // out of range
}

}  // namespace
}  // namespace forcesync::config
