// The arm's config: its key table (every key dotted, in range by the table, round-tripping, with
// who reads it), the deprecated spellings, and the whole-config checks of Validate() — the start
// pose and the learning period against the intention and the tick.

#include "diagrams/arm_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "config/renamed_keys.h"

namespace forcesync::diagrams {
namespace {

using ::testing::HasSubstr;

std::string Refusal(const ArmConfig& c) {
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ArmConfigTest, EveryKeyIsDottedRoundTripsAndSaysWhatItAllows) {
  const ArmConfig c;
  std::set<std::string> names;
  for (const auto& k : c.KeyInfos()) {
    EXPECT_TRUE(names.insert(k.key).second) << k.key;
    EXPECT_NE(k.key.find('.'), std::string::npos) << "not dotted: " << k.key;
    EXPECT_FALSE(k.allowed.empty()) << k.key;
    EXPECT_FALSE(k.used_by.empty()) << k.key;
    ArmConfig copy = c;
    EXPECT_EQ(copy.SetValue(k.key, k.value).key, k.key);
    EXPECT_EQ(Refusal(copy), "") << k.key;
  }
  // No key is both a value and a group (as "integrator" and "integrator.rtol" were).
  for (const std::string& n : names)
    for (const std::string& m : names) EXPECT_NE(m.rfind(n + ".", 0), 0u) << n << " / " << m;
  for (const auto& r : config::RenamedKeys()) EXPECT_EQ(names.count(r.old_key), 0u);
}

TEST(ArmConfigTest, TheOldSpellingsStillSetTheNewKeys) {
  ArmConfig c;
  EXPECT_EQ(c.SetValue("controller_period", "0.002").key, "controller.period");
  EXPECT_EQ(c.SetValue("log_period", "0.004").key, "log.period");
  EXPECT_EQ(c.SetValue("integrator", "rk4").key, "integrator.method");
  EXPECT_EQ(c.SetValue("duration", "3").key, "run.duration");
  EXPECT_EQ(c.SetValue("scenario", "periodic").key, "run.scenario");
  EXPECT_EQ(c.SetValue("controller", "nn").key, "run.controller");
  EXPECT_EQ(c.loop.controller_period, 0.002);
  EXPECT_EQ(c.loop.log_period, 0.004);
  EXPECT_EQ(c.loop.integrator, systems::IntegratorKind::kRk4);
  EXPECT_EQ(c.loop.duration, 3.0);
  EXPECT_EQ(c.loop.law, "nn");
  EXPECT_EQ(c.SetValue("arm.backend", "closed-form").key, "arm.backend");  // a synonym of analytic
  EXPECT_EQ(c.arm.backend, plants::ArmBackend::kClosedForm);
}

TEST(ArmConfigTest, RangesComeFromTheTableAndBoundTheRates) {
  ArmConfig c;
  c.loop.controller_period = 1e-9;
  EXPECT_EQ(Refusal(c), "controller.period = 1e-09 is out of range; allowed: [1e-6, 0.1] s");
  c = {};
  c.loop.duration = 1e-310;
  EXPECT_THAT(Refusal(c), HasSubstr("run.duration = 1e-310 is out of range; allowed: 0 or "
                                    "[1e-6, 1e6] s"));
  c = {};
  c.loop.settings.fixed_step = 1e-300;
  EXPECT_THAT(Refusal(c), HasSubstr("integrator.fixed_step = 1e-300 is out of range; allowed: "
                                    ">= 1e-7 s"));
  c = {};
  c.loop.human.k_h = std::nan("");
  EXPECT_EQ(Refusal(c), "human.k_h = nan is out of range; allowed: > 0 N/m");
  c = {};
  c.loop.settings.max_step = std::numeric_limits<double>::infinity();  // "no largest step"
  EXPECT_EQ(Refusal(c), "");
}

TEST(ArmConfigTest, TheStartPoseMustBeNonSingularAndTheIKsOwn) {
  ArmConfig c;
  c.arm.initial_q[1] = 0.0;
  EXPECT_THAT(Refusal(c), HasSubstr("arm.q2 = 0 rad is out of range; allowed: [0.01, pi - "
                                    "0.01] rad"));
  EXPECT_THAT(Refusal(c), HasSubstr("singular"));
  c.arm.initial_q[1] = -2.0;  // the elbow-down branch the closed-form IK does not take
  EXPECT_THAT(Refusal(c), HasSubstr("elbow-up"));
  c.ik_kind = InverseKinematicsKind::kIntegrated;  // which follows the arm from where it is
  EXPECT_EQ(Refusal(c), "");
  c.arm.initial_q[1] = std::numbers::pi;
  EXPECT_THAT(Refusal(c), HasSubstr("|sin arm.q2|"));
  c = {};
  c.arm.initial_q[0] += 2 * std::numbers::pi;  // the same tip, an angle the IK does not return
  EXPECT_THAT(Refusal(c), HasSubstr("arm.q1 = 5.23598775598 rad is out of range: the "
                                    "closed-form inverse kinematics gives q1 = -1.0471975512"));
}

TEST(ArmConfigTest, TheLearningPeriodIsATickMultipleAndAPeriodOfTheIntention) {
  ArmConfig c;
  c.loop.scenario = Scenario::kPeriodic;
  c.loop.law = "learning";
  EXPECT_EQ(Refusal(c), "");
  c.loop.laws.SetNumber("learning.period", 3.0);
  EXPECT_THAT(Refusal(c),
              HasSubstr("learning.period = 3 is out of range; allowed: 0 (the intention's "
                        "period) or a whole multiple of the intention's period, 2 "
                        "pi/intention.omega = 4 s with intention.omega = "
                        "1.57079632679 rad/s"));
  c.loop.laws.SetNumber("learning.period", 8.0);
  EXPECT_EQ(Refusal(c), "");
  c.loop.laws.SetNumber("learning.period", 0.0);
  c.omega = 1.0;  // T = 2π s: not a whole number of 1 ms ticks
  EXPECT_THAT(Refusal(c), HasSubstr("learning.period = 6.28318530718 is out of range; allowed: a "
                                    "whole number of controller periods (controller.period = "
                                    "0.001 s); learning.period = 0, so T = the intention's "
                                    "period, 2 pi/intention.omega = 6.28318530718 s with "
                                    "intention.omega = 1 rad/s; set learning.period = 6.283 "
                                    "explicitly"));
  c.loop.laws.SetNumber("learning.period", 6.283);  // within half a tick of 2π
  EXPECT_EQ(Refusal(c), "");
  c = {};
  c.loop.law = "learning";
  c.omega = 1e-9;  // one period of memory would be 6e12 samples
  EXPECT_THAT(Refusal(c), HasSubstr("at most 1000000 samples of learning memory"));
}

TEST(ArmConfigTest, KeysInEffectFollowTheControllerScenarioAndIntegrator) {
  ArmConfig c;
  c.loop.law = "impedance";
  EXPECT_FALSE(c.KeyInEffect("adaptive.gamma"));
  EXPECT_FALSE(c.KeyInEffect("learning.gamma"));
  EXPECT_TRUE(c.KeyInEffect("human.k_h"));
  EXPECT_TRUE(c.KeyInEffect("controller_period"));  // any spelling
  EXPECT_FALSE(c.KeyInEffect("no.such.key"));
  EXPECT_TRUE(c.KeyInEffect("intention.target"));
  EXPECT_FALSE(c.KeyInEffect("intention.omega"));
  EXPECT_FALSE(c.KeyInEffect("integrator.fixed_step"));
  c.loop.integrator = systems::IntegratorKind::kRk4;
  EXPECT_TRUE(c.KeyInEffect("integrator.fixed_step"));
  EXPECT_FALSE(c.KeyInEffect("integrator.rtol"));
  c.loop.law = "nn";
  EXPECT_TRUE(c.KeyInEffect("nn.width"));
  EXPECT_FALSE(c.KeyInEffect("learning.seed"));
  for (const auto& k : c.KeyInfos()) {
    if (k.key == "learning.seed") {
      EXPECT_EQ(k.used_by, "learning");
    }
  }
}

}  // namespace
}  // namespace forcesync::diagrams
