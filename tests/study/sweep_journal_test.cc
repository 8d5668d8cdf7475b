#include "study/sweep_journal.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>

#include "study/usage_error.h"
#include "tests/support/test_directory.h"

namespace forcesync::study {
namespace {

namespace fs = std::filesystem;

class SweepJournalTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }
  static SweepRow Row(long index, std::string text) {
    return SweepRow{index, {std::to_string(index), std::move(text), "x,y \"quoted\""}};
  }
  std::string Read(const fs::path& p) const {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  /// The journals of dir_ hold run 0 and one torn line (row 1's).
  void ExpectRowZeroAndOneTornLine(std::optional<size_t> verdict_column = std::nullopt) const {
    JournalReadReport report;
    const std::vector<SweepRow> rows =
        SweepJournal::ReadAll(dir_, "abc", 3, 10, &report, verdict_column);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].index, 0);
    EXPECT_EQ(report.torn_lines, 1);
  }
  forcesync::test::TestDirectory scratch_{"sweep_journal_test"};
  fs::path dir_;
};

TEST_F(SweepJournalTest, Crc32IsTheIeeeChecksum) {
  EXPECT_EQ(SweepJournal::Crc32("123456789"), 0xCBF43926u);  // the standard check value
  EXPECT_EQ(SweepJournal::Crc32(""), 0u);
}

TEST_F(SweepJournalTest, RowsRoundTripWithQuotingAndAreMergedByIndex) {
  {
    SweepJournal j(dir_ / "journal" / "shard-0-of-2.csv", "abc", 3);
    j.Append(Row(4, "four"));
    j.Append(Row(0, "zero"));
  }
  {
    SweepJournal j(dir_ / "journal" / "shard-1-of-2.csv", "abc", 3);
    j.Append(Row(1, "one"));
    j.Append(Row(0, "zero"));  // the same run twice (e.g. resumed elsewhere): kept once
  }
  JournalReadReport report;
  const std::vector<SweepRow> rows = SweepJournal::ReadAll(dir_ / "journal", "abc", 3, 10, &report);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].index, 0);
  EXPECT_EQ(rows[1].index, 1);
  EXPECT_EQ(rows[2].index, 4);
  EXPECT_EQ(rows[2].fields[2], "x,y \"quoted\"");
  EXPECT_EQ(report.files, 2);
  EXPECT_EQ(report.rows, 4);
  EXPECT_EQ(report.duplicates, 1);
  EXPECT_EQ(report.torn_lines, 0);
  // Another plan's journal is not read; a row beyond the plan's size is not either.
  EXPECT_TRUE(SweepJournal::ReadAll(dir_ / "journal", "other", 3, 10).empty());
  EXPECT_EQ(SweepJournal::ReadAll(dir_ / "journal", "abc", 3, 4).size(), 2u);
}

TEST_F(SweepJournalTest, ATornLastLineAndACorruptedLineAreIgnoredAndAppendingContinuesCleanly) {
  const fs::path file = dir_ / "j.csv";
  {
    SweepJournal j(file, "abc", 3);
    j.Append(Row(0, "zero"));
    j.Append(Row(1, "one"));
  }
  std::string text = Read(file);
  // Corrupt row 0's text (its checksum no longer matches) and cut row 1 short (no newline).
  text.replace(text.find("zero"), 4, "ZERO");
  text.resize(text.size() - 5);
  { std::ofstream(file, std::ios::binary | std::ios::trunc) << text; }
  JournalReadReport report;
  EXPECT_TRUE(SweepJournal::ReadAll(dir_, "abc", 3, 10, &report).empty());
  EXPECT_EQ(report.torn_lines, 2);
  {
    SweepJournal j(file, "abc", 3);  // reopened on --resume
    j.Append(Row(1, "one"));
  }
  const std::vector<SweepRow> rows = SweepJournal::ReadAll(dir_, "abc", 3, 10);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].fields[1], "one");
}

TEST_F(SweepJournalTest, ALineMissingOnlyItsNewlineStaysTornWhenTheJournalIsReopened) {
  const fs::path file = dir_ / "j.csv";
  {
    SweepJournal j(file, "abc", 3);
    j.Append(Row(0, "zero"));
    j.Append(Row(1, "one"));
  }
  std::string text = Read(file);
  text.pop_back();  // only the final newline is missing: the checksum of the line still holds
  { std::ofstream(file, std::ios::binary | std::ios::trunc) << text; }
  {
    SweepJournal j(file, "abc", 3);  // reopened on --resume: ends the line with a mark
  }
  ExpectRowZeroAndOneTornLine();
}

TEST_F(SweepJournalTest, AnUnknownVerdictUnderAValidChecksumIsTornWhenTheColumnIsNamed) {
  const fs::path file = dir_ / "j.csv";
  {
    SweepJournal j(file, "abc", 3);
    j.Append(SweepRow{0, {"0", "converged", "x"}});
    j.Append(SweepRow{1, {"1", "wobbly", "x"}});
  }
  EXPECT_EQ(SweepJournal::ReadAll(dir_, "abc", 3, 10).size(), 2u);  // no column named: both
  ExpectRowZeroAndOneTornLine(1);
}

TEST_F(SweepJournalTest, OneWriterPerJournalAndOnePlanPerJournal) {
  const fs::path file = dir_ / "j.csv";
  SweepJournal j(file, "abc", 3);
  EXPECT_THROW(SweepJournal(file, "abc", 3), UsageError);  // locked
  try {
    SweepJournal other(dir_ / "k.csv", "abc", 3);
  } catch (...) {
    FAIL() << "another file is not locked";
  }
  { SweepJournal k(dir_ / "k2.csv", "abc", 3); }
  try {
    SweepJournal wrong(dir_ / "k2.csv", "def", 3);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("belongs to another sweep"));
  }
}

}  // namespace
}  // namespace forcesync::study
