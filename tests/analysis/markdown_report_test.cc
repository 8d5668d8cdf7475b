#include "analysis/markdown_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "tests/support/test_directory.h"

namespace forcesync::analysis {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(MarkdownReportTest, BuildsTheDocument) {
  MarkdownReport r;
  r.AddHeading(1, "Point-to-point case")
      .AddParagraph("x_h = 0.25 m, γ = 0.01.")
      .AddTable({"method", "f(0) [N]", "t(|f|<0.1 N) [s]", "steps"},
                {{"impedance", -2.5771234, 9.7, 15000}, {"adaptive", -2.577, 6.0, 15000u}})
      .AddImage("force", "fig5.png")
      .AddBulletList({"one", "two"})
      .AddCodeBlock("forcesync run p2p", "sh");
  EXPECT_EQ(r.text(),
            "# Point-to-point case\n"
            "\n"
            "x_h = 0.25 m, γ = 0.01.\n"
            "\n"
            "| method | f(0) [N] | t(\\|f\\|<0.1 N) [s] | steps |\n"
            "| --- | ---: | ---: | ---: |\n"
            "| impedance | -2.577 | 9.7 | 15000 |\n"
            "| adaptive | -2.577 | 6 | 15000 |\n"
            "\n"
            "![force](fig5.png)\n"
            "\n"
            "- one\n"
            "- two\n"
            "\n"
            "```sh\n"
            "forcesync run p2p\n"
            "```\n");
}

TEST(MarkdownReportTest, NumberFormats) {
  MarkdownReport r;
  const double inf = std::numeric_limits<double>::infinity();
  r.AddTable({"a", "b"}, {{3.14159265, 1e-7}, {inf, std::nan("")}, {true, "x|y"}},
             MarkdownReport::NumberFormat{'f', 2});
  EXPECT_THAT(r.text(), HasSubstr("| 3.14 | 0.00 |"));
  EXPECT_THAT(r.text(), HasSubstr("| inf | NaN |"));
  EXPECT_THAT(r.text(), HasSubstr("| yes | x\\|y |"));
  EXPECT_THAT(r.text(), HasSubstr("| --- | --- |"));  // mixed columns are left-aligned
  MarkdownReport e;
  e.AddTable({"v"}, {{1234.5}}, MarkdownReport::NumberFormat{'e', 3});
  EXPECT_THAT(e.text(), HasSubstr("| 1.234e+03 |"));
}

TEST(MarkdownReportTest, ImagePathWithSpaces) {
  MarkdownReport r;
  r.AddImage("a [b]", "my figs/fig 1.png");
  EXPECT_EQ(r.text(), "![a \\[b\\]](<my figs/fig 1.png>)\n");
}

TEST(MarkdownReportTest, RefusesBadInput) {
  MarkdownReport r;
  EXPECT_THROW(r.AddHeading(0, "x"), std::invalid_argument);
  EXPECT_THROW(r.AddHeading(7, "x"), std::invalid_argument);
  try {
    r.AddTable({"a", "b"}, {{1, 2}, {3}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("row 1 has 1 cells but the header has 2"));
  }
  EXPECT_THROW(r.AddTable({"a"}, {{1}}, MarkdownReport::NumberFormat{'x', 2}),
               std::invalid_argument);
  EXPECT_TRUE(r.text().empty());
}

TEST(MarkdownReportTest, WritesAtomically) {
  const forcesync::test::TestDirectory scratch("forcesync-md-test");
  const fs::path& dir = scratch.path();
  MarkdownReport r;
  r.AddHeading(2, "Results").AddParagraph("ok");
  const fs::path path = dir / "report.md";
  r.WriteTo(path);
  EXPECT_EQ(ReadAll(path), "## Results\n\nok\n");
  r.AddParagraph("more");
  r.WriteTo(path);  // overwrite
  EXPECT_EQ(ReadAll(path), "## Results\n\nok\n\nmore\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  const fs::path bad = dir / "missing" / "report.md";
  try {
    r.WriteTo(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("MarkdownReport: cannot write '" + bad.string() + "'"));
  }
}

}  // namespace
}  // namespace forcesync::analysis
