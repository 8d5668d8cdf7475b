// The documented unstable regions of the arm's and the wrist's laws (RigDefinition::
// KnownInstabilities): each is found where the docs put it and nowhere else, and a user's law (not
// the paper's) is in none of them.

#include "study/known_instabilities.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "control/intention_law_registry.h"
#include "diagrams/arm_config.h"
#include "diagrams/wrist_config.h"
#include "rigs/arm_rig.h"
#include "rigs/wrist_rig.h"

namespace forcesync::rigs {
namespace {

using diagrams::ArmConfig;
using diagrams::Scenario;
using diagrams::WristConfig;
using study::KnownInstability;
using ::testing::HasSubstr;

const ArmRig kArm;
const WristRig kWrist;

std::vector<KnownInstability> KnownInstabilitiesOf(const diagrams::RigConfig& c) {
  if (c.rig_name() == "arm") return kArm.KnownInstabilities(c);
  return kWrist.KnownInstabilities(c);
}

std::vector<std::string> Ids(const std::vector<KnownInstability>& found) {
  std::vector<std::string> ids;
  for (const KnownInstability& k : found) ids.push_back(k.id);
  return ids;
}

TEST(KnownInstabilitiesTest, TheDefaultsAndThePapersWindowsAreInNoRegion) {
  for (Scenario s : {Scenario::kPointToPoint, Scenario::kPeriodic, Scenario::kArbitrary})
    for (const char* c : {"impedance", "adaptive", "learning", "nn"}) {
      ArmConfig arm;
      arm.loop.scenario = s;
      arm.loop.law = c;
      EXPECT_TRUE(KnownInstabilitiesOf(arm).empty());
      WristConfig wrist;
      wrist.loop.scenario = s;
      wrist.loop.law = c;
      EXPECT_TRUE(KnownInstabilitiesOf(wrist).empty());
    }
}

TEST(KnownInstabilitiesTest, LearningPastThirtySixSecondsIsWarnedWithItsReference) {
  ArmConfig c;
  c.loop.scenario = Scenario::kPeriodic;
  c.loop.law = "learning";
  c.loop.duration = 36.0;
  EXPECT_TRUE(KnownInstabilitiesOf(c).empty());
  c.loop.duration = 60.0;
  const auto found = KnownInstabilitiesOf(c);
  ASSERT_EQ(Ids(found), std::vector<std::string>{"arm-learning-long-run"});
  EXPECT_THAT(found[0].message, HasSubstr("run.duration = 60 s"));
  EXPECT_THAT(found[0].message, HasSubstr("45 s"));
  EXPECT_EQ(found[0].reference, "docs/controller_recipe.md §9; docs/equations.md §8");
  EXPECT_EQ(found[0].message.find('\n'), std::string::npos);  // one line
  EXPECT_EQ(found[0].ToJson()["id"], "arm-learning-long-run");
  // Not the paper's law: not the paper's region.
  auto& laws = control::IntentionLawRegistry::Global();
  if (laws.Find("users_law") == nullptr) {
    control::IntentionLaw users_law;
    users_law.name = "users_law";
    users_law.help = "a user's law (the rest position stays at the start)";
    laws.Register(std::move(users_law));
  }
  c.loop.law = "users_law";
  EXPECT_TRUE(KnownInstabilitiesOf(c).empty());
  // A robust variant of the paper's law: neither.
  c.loop.law = "learning";
  c.loop.law_options.boundary_layer = 0.05;
  EXPECT_TRUE(KnownInstabilitiesOf(c).empty());
}

TEST(KnownInstabilitiesTest, AFastShaperWithTheLearningOrNetworkLaw) {
  ArmConfig c;
  c.loop.law = "learning";
  c.loop.shaper_omega = 35.0;
  EXPECT_TRUE(KnownInstabilitiesOf(c).empty());  // 1 ms: fine up to 40 rad/s
  c.loop.controller_period = 2e-3;
  EXPECT_EQ(Ids(KnownInstabilitiesOf(c)), std::vector<std::string>{"arm-learning-fast-shaper"});
  c.loop.controller_period = 1e-3;
  c.loop.shaper_omega = 50.0;
  EXPECT_EQ(Ids(KnownInstabilitiesOf(c)), std::vector<std::string>{"arm-learning-fast-shaper"});
  c.loop.law = "nn";
  c.loop.scenario = Scenario::kArbitrary;
  EXPECT_TRUE(KnownInstabilitiesOf(c).empty());  // the 4 s case stays bounded
  c.loop.duration = 12.0;
  EXPECT_EQ(Ids(KnownInstabilitiesOf(c)), std::vector<std::string>{"arm-nn-fast-shaper-long-run"});
}

TEST(KnownInstabilitiesTest, AnIntentionBeyondTheArmsReach) {
  ArmConfig c;
  c.target = 0.39;
  EXPECT_TRUE(KnownInstabilitiesOf(c).empty());
  c.target = 0.5;
  const auto found = KnownInstabilitiesOf(c);
  ASSERT_EQ(Ids(found), std::vector<std::string>{"arm-intention-out-of-reach"});
  EXPECT_THAT(found[0].message, HasSubstr("beyond the arm's reach of 0.4 m"));
  c.target = 0.25;
  c.loop.scenario = Scenario::kPeriodic;
  c.amplitude = 0.25;  // 0.2 ± 0.25
  EXPECT_EQ(Ids(KnownInstabilitiesOf(c)), std::vector<std::string>{"arm-intention-out-of-reach"});
}

TEST(KnownInstabilitiesTest, TheWristsAdaptiveLawAtPerTickGains) {
  WristConfig w;
  w.loop.law = "adaptive";
  w.loop.laws.SetNumber("adaptive.gamma", 2.5);
  EXPECT_TRUE(KnownInstabilitiesOf(w).empty());
  w.loop.laws.SetNumber("adaptive.gamma", 60.0);
  EXPECT_EQ(Ids(KnownInstabilitiesOf(w)), std::vector<std::string>{"wrist-adaptive-large-gamma"});
  // The paper's 0.06 read per tick is the same continuous gain, 60: warned, naming the reading.
  w.loop.laws.SetNumber("adaptive.gamma", 0.06);
  w.loop.law_options.gamma_reading = control::GammaReading::kPerTick;
  const auto per_tick = KnownInstabilitiesOf(w);
  ASSERT_EQ(Ids(per_tick), std::vector<std::string>{"wrist-adaptive-large-gamma"});
  EXPECT_NE(per_tick[0].message.find("per tick (a continuous gain of 60)"), std::string::npos)
      << per_tick[0].message;
  // With the corrected law and a boundary layer (paper --rig wrist's reading) it is not the
  // paper's law any more, and the docs show it bounded.
  w.loop.law_options.c_h_law = control::CHatLaw::kCorrected;
  w.loop.law_options.boundary_layer = 0.05;
  EXPECT_TRUE(KnownInstabilitiesOf(w).empty());
  w.loop.law_options = {};
  w.loop.laws.SetNumber("adaptive.gamma", 60.0);
  w.loop.scenario = Scenario::kArbitrary;  // documented to work there
  EXPECT_TRUE(KnownInstabilitiesOf(w).empty());
}

}  // namespace
}  // namespace forcesync::rigs
