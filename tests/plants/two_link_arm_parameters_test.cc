#include "plants/two_link_arm_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace forcesync::plants {
namespace {

// Runs Validate() and returns its message ("" if it did not throw std::invalid_argument).
std::string ValidationMessage(const TwoLinkArmParameters& p) {
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TwoLinkArmParametersTest, DefaultsAreThePapers) {
  const TwoLinkArmParameters p;
  EXPECT_EQ(p.m1, 2.0);
  EXPECT_EQ(p.m2, 2.0);
  EXPECT_EQ(p.l1, 0.2);
  EXPECT_EQ(p.l2, 0.2);
  EXPECT_EQ(p.lc1, 0.1);
  EXPECT_EQ(p.lc2, 0.1);
  EXPECT_EQ(p.I1, 0.027);
  EXPECT_EQ(p.I2, 0.027);
  EXPECT_NO_THROW(p.Validate());
}

TEST(TwoLinkArmParametersTest, InnerLoopParametersOfTheDefaultsAreThePapers) {
  const Eigen::Vector3d upsilon = TwoLinkArmParameters{}.InnerLoopParameters();
  EXPECT_NEAR(upsilon[0], 0.174, 1e-15);
  EXPECT_NEAR(upsilon[1], 0.04, 1e-15);
  EXPECT_NEAR(upsilon[2], 0.047, 1e-15);
}

TEST(TwoLinkArmParametersTest, InnerLoopParametersFollowTheFormula) {
  const TwoLinkArmParameters p{
      .m1 = 1.5, .m2 = 0.7, .l1 = 0.3, .l2 = 0.25, .lc1 = 0.12, .lc2 = 0.2, .I1 = 0.01, .I2 = 0.02};
  const Eigen::Vector3d upsilon = p.InnerLoopParameters();
  EXPECT_DOUBLE_EQ(upsilon[0], 1.5 * 0.12 * 0.12 + 0.01 + 0.7 * 0.3 * 0.3 + 0.7 * 0.2 * 0.2 + 0.02);
  EXPECT_DOUBLE_EQ(upsilon[1], 0.7 * 0.3 * 0.2);
  EXPECT_DOUBLE_EQ(upsilon[2], 0.7 * 0.2 * 0.2 + 0.02);
}

TEST(TwoLinkArmParametersTest, CentreOfMassAtTheLinkEndIsAllowed) {
  TwoLinkArmParameters p;
  p.lc1 = p.l1;
  p.lc2 = p.l2;
  EXPECT_NO_THROW(p.Validate());
}

struct BadValue {
  const char* name;
  double TwoLinkArmParameters::*member;
  double value;
  const char* value_text;
  const char* range_text;
};

class TwoLinkArmParametersRefusalTest : public ::testing::TestWithParam<BadValue> {};

TEST_P(TwoLinkArmParametersRefusalTest, NamesParameterValueAndRange) {
  const BadValue& bad = GetParam();
  TwoLinkArmParameters p;
  p.*bad.member = bad.value;
  const std::string message = ValidationMessage(p);
  ASSERT_FALSE(message.empty()) << bad.name << " = " << bad.value << " was accepted";
  EXPECT_NE(message.find(std::string(bad.name) + " = " + bad.value_text), std::string::npos)
      << message;
  EXPECT_NE(message.find(bad.range_text), std::string::npos) << message;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    AllParameters, TwoLinkArmParametersRefusalTest,
    ::testing::Values(BadValue{"m1", &TwoLinkArmParameters::m1, 0.0, "0", "> 0 kg"},
                      BadValue{"m2", &TwoLinkArmParameters::m2, -2.0, "-2", "> 0 kg"},
                      BadValue{"m1", &TwoLinkArmParameters::m1, kNaN, "nan", "finite and > 0"},
                      BadValue{"l1", &TwoLinkArmParameters::l1, -0.2, "-0.2", "> 0 m"},
                      BadValue{"l2", &TwoLinkArmParameters::l2, kInf, "inf", "finite and > 0"},
                      BadValue{"lc1", &TwoLinkArmParameters::lc1, 0.0, "0", "0 < lc1 <= l1"},
                      BadValue{"lc2", &TwoLinkArmParameters::lc2, 0.25, "0.25",
                               "0 < lc2 <= l2 (= 0.20000000000000001) m"},
                      BadValue{"I1", &TwoLinkArmParameters::I1, -0.027, "-0.027", "> 0 kg m^2"},
                      BadValue{"I2", &TwoLinkArmParameters::I2, 0.0, "0", "> 0 kg m^2"}),
    [](const ::testing::TestParamInfo<BadValue>& info) {
      return std::string(info.param.name) + "_" + std::to_string(info.index);
    });

TEST(TwoLinkArmParametersTest, MessageNamesTheStruct) {
  TwoLinkArmParameters p;
  p.m2 = -1.0;
  EXPECT_EQ(ValidationMessage(p),
            "TwoLinkArmParameters: m2 = -1 is out of range; allowed: finite and > 0 kg");
}

}  // namespace
}  // namespace forcesync::plants
