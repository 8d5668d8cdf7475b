// The YAML config reader: flattening, and every refusal that keeps a hostile file cheap (size,
// depth, alias expansion and cycles, checked on the event stream before anything is expanded)
// and every one that keeps a careless file from being misread (duplicates, extra documents,
// merge keys, lists, empty values), each naming the line (and column).

#include "config/yaml_config_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/usage_error.h"

namespace forcesync::config {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string Refusal(const std::string& yaml, const YamlLimits& limits = {}) {
  try {
    YamlConfigReader::Parse(yaml, "c.yaml", limits);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlConfigReaderTest, FlattensNestedMapsFlowMapsAndDottedKeysWithTheirLines) {
  const auto items = YamlConfigReader::Parse(
      "# a comment\n"
      "run:\n"
      "  scenario: periodic\n"
      "human: {k_h: 60, c_h: 1.5}\n"
      "integrator.rtol: 1e-7\n"
      "x: .inf\n"
      "y: \"quoted: text\"\n",
      "c.yaml");
  ASSERT_EQ(items.size(), 6u);
  EXPECT_EQ(items[0].key, "run.scenario");
  EXPECT_EQ(items[0].value, "periodic");
  EXPECT_EQ(items[0].line, 3);
  EXPECT_EQ(items[1].key, "human.k_h");
  EXPECT_EQ(items[2].key, "human.c_h");
  EXPECT_EQ(items[2].line, 4);
  EXPECT_EQ(items[3].key, "integrator.rtol");
  EXPECT_EQ(items[4].value, "inf");
  EXPECT_EQ(items[5].value, "quoted: text");
  EXPECT_TRUE(YamlConfigReader::Parse("", "c.yaml").empty());
  EXPECT_TRUE(YamlConfigReader::Parse("# only a comment\n", "c.yaml").empty());
  EXPECT_TRUE(YamlConfigReader::Parse("---\n", "c.yaml").empty());
}

TEST(YamlConfigReaderTest, ASmallAliasIsExpandedAtItsPlace) {
  const auto items = YamlConfigReader::Parse(
      "defaults: &d {k_h: 60, c_h: 1}\nhuman: *d\nsensor:\n  bias: &b 0.1\nother: *b\n", "c.yaml");
  ASSERT_EQ(items.size(), 6u);
  EXPECT_EQ(items[2].key, "human.k_h");
  EXPECT_EQ(items[3].key, "human.c_h");
  EXPECT_EQ(items[5].key, "other");
  EXPECT_EQ(items[5].value, "0.1");
}

std::string AliasBomb(int levels) {
  std::string yaml = "l0: &l0 {a: 1, b: 1}\n";
  for (int i = 1; i < levels; ++i) {
    const std::string me = std::to_string(i), prev = std::to_string(i - 1);
    yaml.append("l").append(me).append(": &l").append(me).append(" {a: *l").append(prev);
    yaml.append(", b: *l").append(prev).append("}\n");
  }
  return yaml;
}

TEST(YamlConfigReaderTest, AliasBombsAndCyclesAreRefusedBeforeExpansion) {
  // 2^30 nodes if expanded: refused at once (the test would not finish otherwise).
  const auto start = std::chrono::steady_clock::now();
  const std::string bomb = Refusal(AliasBomb(30));
  EXPECT_THAT(bomb, HasSubstr("aliases expand the document beyond"));
  EXPECT_THAT(bomb, StartsWith("c.yaml:"));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  // The budget is a factor of the file size: 10 levels of doubling fit a factor of 2^11.
  YamlLimits generous;
  generous.expansion_factor = 4096;
  EXPECT_EQ(Refusal(AliasBomb(10), generous), "");
  EXPECT_THAT(Refusal(AliasBomb(10)), HasSubstr("aliases expand"));
  // The column is the alias's '*' (column 11), the place to edit.
  EXPECT_THAT(Refusal("a: &a {b: *a}\n"), HasSubstr("c.yaml:1:11: an alias refers to a node that "
                                                    "contains it (an alias cycle)"));
  EXPECT_THAT(Refusal("a: &a [1, *a]\n"), HasSubstr("alias cycle"));
}

TEST(YamlConfigReaderTest, DepthIsLimitedBeforeTheParserRecursesDeep) {
  std::string flow;
  for (int i = 0; i < 100000; ++i) flow += "{a: ";
  EXPECT_THAT(Refusal(flow + "1" + std::string(100000, '}')),
              HasSubstr("c.yaml:1:65: maps nested deeper than 16 levels"));
  std::string lists(50000, '[');
  EXPECT_THAT(Refusal(lists), HasSubstr("nested deeper"));
  YamlLimits shallow;
  shallow.max_depth = 2;
  EXPECT_EQ(Refusal("a: {b: 1}\n", shallow), "");
  // The column is the '{' of the map one level too deep.
  EXPECT_THAT(Refusal("a: {b: {c: 1}}\n", shallow), HasSubstr("c.yaml:1:8: maps nested deeper"));
}

TEST(YamlConfigReaderTest, DuplicatesAndExtraDocumentsAreRefusedWithBothLines) {
  EXPECT_EQ(Refusal("human:\n  k_h: 60\n  k_h: 70\n"),
            "c.yaml:3: key 'human.k_h' is given twice in this map (first at line 2)");
  EXPECT_EQ(Refusal("human.k_h: 60\nhuman:\n  k_h: 70\n"),
            "c.yaml:3: key 'human.k_h' is given twice (first at line 1)");
  EXPECT_THAT(Refusal("a: 1\n---\nb: 2\n"),
              HasSubstr("c.yaml:2:1: a second YAML document (after '---')"));
  EXPECT_THAT(Refusal("a: 1\n---\n"), HasSubstr("second YAML document"));
  EXPECT_THAT(Refusal("a: 1\n...\n---\nb: 1\n"), HasSubstr("second YAML document"));
}

TEST(YamlConfigReaderTest, SyntaxErrorsNameLineColumnAndYamlCppsReason) {
  const std::string e = Refusal("human:\n  k_h: [60\n");
  EXPECT_THAT(e, StartsWith("c.yaml:3:1: YAML parse error: "));
  EXPECT_GT(e.size(), std::string("c.yaml:3:1: YAML parse error: ").size());
  // yaml-cpp itself accepts a quote left open before the end of the file if a line break comes
  // first (it would read "open " and swallow the rest of the file): refused at the quote.
  EXPECT_EQ(Refusal("a: 'open\n"),
            "c.yaml:1:4: YAML parse error: end of file inside a quoted scalar (the single quote "
            "here is never closed)");
  EXPECT_THAT(Refusal("x: 1\nb: &q !!str \"open\\\"\nc: 2\n"),
              HasSubstr("c.yaml:2:13: YAML parse error: end of file inside a quoted scalar (the "
                        "double quote"));
  EXPECT_THAT(Refusal("a: 'open"), HasSubstr("c.yaml:1:9: YAML parse error: "));
  // Closed quotes, after a byte order mark: an escaped quote does not close, a doubled one neither.
  EXPECT_EQ(Refusal("\xEF\xBB\xBF"
                    "a: 'it''s'\nb: \"\\\\\"\n"),
            "");
  EXPECT_THAT(Refusal("a: *nothing\n"), HasSubstr("c.yaml:1:4: YAML parse error"));
}

TEST(YamlConfigReaderTest, ContentThatCannotBeAKeyIsRefusedNamingIt) {
  EXPECT_EQ(Refusal("inner:\n  K: [5, 7.5]\n"),
            "c.yaml:2: key 'inner.K': lists are not supported; give each component its own key "
            "(e.g. inner.K1, inner.K2)");
  EXPECT_EQ(Refusal("human:\n  k_h:\n"), "c.yaml:2: key 'human.k_h' has no value");
  EXPECT_THAT(Refusal("<<: {k_h: 1}\n"), HasSubstr("c.yaml:1: merge keys (<<)"));
  EXPECT_THAT(Refusal("[1, 2]\n"), HasSubstr("expected a map of config keys"));
  EXPECT_THAT(Refusal("text\n"), HasSubstr("expected a map of config keys"));
  EXPECT_THAT(Refusal("{a: 1}: 2\n"), HasSubstr("a key must be a plain name"));
  EXPECT_THAT(Refusal("a: &x 1\n*x : 2\n"), HasSubstr("a key must be a plain name"));
}

TEST(YamlConfigReaderTest, SizeIsLimitedOnTheTextAndWhileReadingAFile) {
  YamlLimits tiny;
  tiny.max_bytes = 10;
  EXPECT_THAT(Refusal("a: 123456789\n", tiny), HasSubstr("at most 10"));
  std::ofstream(std::filesystem::path(testing::TempDir()) / "big.yaml") << "a: 123456789\n";
  try {
    YamlConfigReader::ReadFile((std::filesystem::path(testing::TempDir()) / "big.yaml").string(),
                               tiny);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("big.yaml: the file is larger than 10 bytes"));
  }
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir());
  try {
    YamlConfigReader::ReadFile(dir.string());
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("it is a directory"));
  }
  try {
    YamlConfigReader::ReadFile((dir / "no-such.yaml").string());
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("No such file"));
  }
  std::ofstream(dir / "ok.yaml") << "human: {k_h: 3}\n";
  EXPECT_EQ(YamlConfigReader::ReadFile((dir / "ok.yaml").string()).at(0).key, "human.k_h");
}

// A device or a FIFO is refused at once, before anything is read (`sweep --config /dev/zero` read
// 7.3 GB in 35 s; a FIFO blocked `simulate` and `sweep` until a writer came).
TEST(YamlConfigReaderTest, WhatIsNotARegularFileIsRefusedAtOnce) {
  try {
    YamlConfigReader::ReadFile("/dev/zero");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot read config '/dev/zero': it is a character device; a "
                                    "config file must be a regular file"));
  }
  const std::filesystem::path fifo = std::filesystem::path(testing::TempDir()) / "config.fifo";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  try {
    YamlConfigReader::ReadFile(fifo.string());  // no writer: a blocking open would hang here
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("it is a FIFO; a config file must be a regular file"));
  }
  std::filesystem::remove(fifo);
}

// The limits alone, for a file whose content is read another way (a sweep file, with lists):
// lists pass, and every limit of a config file holds.
TEST(YamlConfigReaderTest, CheckLimitsAloneAcceptsListsAndRefusesWhatACostlyFileHolds) {
  EXPECT_NO_THROW(YamlConfigReader::CheckLimits("grid:\n  a: [1, 2]\nb: {lin: [1, 5]}\n", "s"));
  auto refusal = [](const std::string& text) {
    try {
      YamlConfigReader::CheckLimits(text, "s.yaml");
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(refusal("base: &b {x: *b}\n"), HasSubstr("s.yaml:1:"));
  EXPECT_THAT(refusal("base: &b {x: *b}\n"), HasSubstr("alias cycle"));
  EXPECT_THAT(refusal("base: {human: &h {k_h: *h}}\n"), HasSubstr("alias cycle"));
  EXPECT_THAT(refusal("a: [&l [*l]]\n"), HasSubstr("alias cycle"));
  EXPECT_THAT(refusal("a: 1\n---\nb: 2\n"), HasSubstr("s.yaml:2:1: a second YAML document"));
  EXPECT_THAT(refusal("a: [1\n"), HasSubstr("YAML parse error"));
  const std::filesystem::path file = std::filesystem::path(testing::TempDir()) / "lists.yaml";
  std::ofstream(file) << "grid: {a: [1, 2]}\n";
  EXPECT_EQ(YamlConfigReader::ReadText(file.string()), "grid: {a: [1, 2]}\n");
}

}  // namespace
}  // namespace forcesync::config
