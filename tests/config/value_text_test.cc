// The one parser of the key system: every spelling it takes and every refusal, with the key named.

#include "config/value_text.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace forcesync::config {
namespace {

using ::testing::HasSubstr;

std::string Refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ValueTextTest, NumbersAreTheWholeTextAsADouble) {
  EXPECT_EQ(ParseNumber("k", "1e-3"), 1e-3);
  EXPECT_EQ(ParseNumber("k", "-0.5"), -0.5);
  EXPECT_TRUE(std::isinf(ParseNumber("k", "inf")));  // ranges decide whether it is allowed
  EXPECT_EQ(Refusal([] { ParseNumber("human.k_h", "60x"); }), "human.k_h: '60x' is not a number");
  EXPECT_EQ(Refusal([] { ParseNumber("human.k_h", ""); }), "human.k_h: '' is not a number");
  EXPECT_EQ(Refusal([] { ParseNumber("human.k_h", " 60"); }), "human.k_h: ' 60' is not a number");
}

TEST(ValueTextTest, WholeNumbersMayBeWrittenAsNumbersThatAreWhole) {
  EXPECT_EQ(ParseWhole("n", "42", 0, 100), 42);
  EXPECT_EQ(ParseWhole("n", "1e2", 0, 100), 100);
  EXPECT_EQ(ParseWhole("n", "5.0", 0, 100), 5);
  EXPECT_EQ(Refusal([] { ParseWhole("count", "1.5", 0, 100); }),
            "count: '1.5' is not a whole number; allowed: a whole number from 0 to 100");
  // 1e9 is a whole number — too large, not malformed (issue 19: "count: 1e9 told 'is not a whole
  // number'").
  EXPECT_EQ(Refusal([] { ParseWhole("count", "1e9", 1, 1000000); }),
            "count = 1e9 is out of range (too large); allowed: a whole number from 1 to 1000000");
  EXPECT_EQ(Refusal([] { ParseWhole("count", "-2", 0, 10); }),
            "count = -2 is out of range; allowed: a whole number from 0 to 10");
  EXPECT_THAT(Refusal([] { ParseWhole("n", "inf", 0, 10); }), HasSubstr("is not a whole number"));
}

TEST(ValueTextTest, BooleansHaveOneSetOfSpellingsEverywhere) {
  for (const char* yes : {"true", "yes", "on", "1"}) EXPECT_TRUE(ParseBool("b", yes)) << yes;
  for (const char* no : {"false", "no", "off", "0"}) EXPECT_FALSE(ParseBool("b", no)) << no;
  EXPECT_EQ(Refusal([] { ParseBool("monitor.lyapunov", "True"); }),
            "monitor.lyapunov: 'True' is not a boolean; allowed: true | false (also yes | no, on | "
            "off, 1 | 0)");
  EXPECT_EQ(BoolText(true), "true");
  EXPECT_EQ(BoolText(false), "false");
}

TEST(ValueTextTest, MillisecondDurationsAreSecondsThatAreWholeMilliseconds) {
  EXPECT_EQ(ParseMilliseconds("t", "0.01", 1, 65535).count(), 10);
  EXPECT_EQ(ParseMilliseconds("t", "1", 1, 65535).count(), 1000);
  EXPECT_EQ(Refusal([] { ParseMilliseconds("epos2.heartbeat_period", "0.0105", 1, 65535); }),
            "epos2.heartbeat_period = 0.0105 s is out of range; allowed: a whole number of "
            "milliseconds from 0.001 to 65.535 s");
  EXPECT_THAT(Refusal([] { ParseMilliseconds("t", "0", 1, 10); }), HasSubstr("out of range"));
  EXPECT_THAT(Refusal([] { ParseMilliseconds("t", "inf", 1, 10); }), HasSubstr("out of range"));
}

TEST(ValueTextTest, ChoicesAreExactAndTheRefusalListsThem) {
  const std::string_view names[] = {"paper", "corrected"};
  EXPECT_EQ(ParseChoice("estimator.c_h_law", "corrected", names), 1u);
  EXPECT_EQ(Refusal([&] { ParseChoice("estimator.c_h_law", "Paper", names); }),
            "estimator.c_h_law: 'Paper' is unknown; allowed: paper, corrected");
  EXPECT_EQ(ChoicesText(names), "paper | corrected");
}

TEST(ValueTextTest, NumbersShowAsTheTablesShowThem) {
  EXPECT_EQ(FormatNumber(0.001), "0.001");
  EXPECT_EQ(FormatNumber(1.0 / 3.0), "0.333333333333");
  EXPECT_EQ(FormatNumber(std::nan("")), "");  // unset
  EXPECT_EQ(FormatShort(1e-6), "1e-6");
  EXPECT_EQ(FormatShort(1e6), "1e6");
  EXPECT_EQ(Refusal([] { Require(false, "k", -1, "> 0"); }),
            "k = -1 is out of range; allowed: > 0");
  EXPECT_EQ(Refusal([] { Require(false, "k", std::nan(""), "> 0"); }),
            "k = nan is out of range; allowed: > 0");
}

}  // namespace
}  // namespace forcesync::config
