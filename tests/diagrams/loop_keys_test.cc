// The keys every rig shares, declared once (diagrams/loop_keys.h): the same key on every rig, with
// the rig's units and defaults; the laws' keys by name, used by their law only; the deprecated
// spellings kept working; a law registered later bringing its keys into every rig's table.

#include "diagrams/loop_keys.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "control/adaptive_estimator.h"
#include "control/intention_law_registry.h"
#include "diagrams/arm_config.h"
#include "diagrams/wrist_config.h"
#include "systems/framework/diagram_builder.h"

namespace forcesync::diagrams {
namespace {

using ::testing::HasSubstr;

const config::KeyInfo* Info(const std::vector<config::KeyInfo>& infos, const std::string& key) {
  for (const config::KeyInfo& k : infos)
    if (k.key == key) return &k;
  return nullptr;
}

TEST(LoopKeysTest, TheSameQuantityHasTheSameKeyOnEveryRigInItsUnits) {
  const ArmConfig arm;
  const WristConfig wrist;
  const auto a = arm.KeyInfos(), w = wrist.KeyInfos();
  for (const char* key : {"run.scenario",
                          "run.controller",
                          "run.duration",
                          "controller.period",
                          "log.period",
                          "plots.renderer",
                          "human.c_h",
                          "human.k_h",
                          "human.k1",
                          "human.k2",
                          "human.adaptation_rate",
                          "intention.csv",
                          "sensor.bias",
                          "sensor.noise",
                          "sensor.seed",
                          "sensor.delay",
                          "impedance.m_d",
                          "impedance.c_d",
                          "impedance.g_d",
                          "adaptive.gamma",
                          "learning.gamma",
                          "learning.period",
                          "learning.seed",
                          "nn.gamma",
                          "nn.grid",
                          "nn.bases",
                          "nn.width",
                          "nn.f_scale",
                          "nn.x_center",
                          "nn.x_scale",
                          "nn.xdot_scale",
                          "nn.epsilon",
                          "nn.constant_basis",
                          "estimator.c_h_law",
                          "robust.boundary_layer",
                          "robust.dead_zone",
                          "robust.estimator_sigma",
                          "robust.c_h_hat_max",
                          "robust.k1_hat_max",
                          "robust.k2_hat_max",
                          "shaper.omega",
                          "integrator.method",
                          "integrator.rtol",
                          "integrator.fixed_step",
                          "monitor.lyapunov",
                          "monitor.stop",
                          "monitor.tolerance",
                          "monitor.state_bound",
                          "monitor.converged_rms",
                          "metrics.threshold"}) {
    ASSERT_NE(Info(a, key), nullptr) << "arm: " << key;
    ASSERT_NE(Info(w, key), nullptr) << "wrist: " << key;
  }
  EXPECT_EQ(Info(a, "human.k_h")->allowed, "> 0 N/m");
  EXPECT_EQ(Info(w, "human.k_h")->allowed, "> 0 N m/rad");
  EXPECT_EQ(Info(a, "nn.epsilon")->allowed, ">= 0 m");
  EXPECT_EQ(Info(w, "nn.epsilon")->allowed, ">= 0 rad");
  EXPECT_EQ(Info(a, "robust.boundary_layer")->allowed, ">= 0 N");
  EXPECT_EQ(Info(w, "robust.boundary_layer")->allowed, ">= 0 N m");
  // The rigs' own defaults: the experiment's gains on the wrist, Section 5.1's on the arm.
  EXPECT_EQ(Info(a, "adaptive.gamma")->value, "0.01");
  EXPECT_EQ(Info(w, "adaptive.gamma")->value, "0.06");
  EXPECT_EQ(Info(w, "learning.gamma")->value, "0.36");
  EXPECT_EQ(Info(a, "nn.grid")->value, "3");
  EXPECT_EQ(Info(w, "nn.grid")->value, "0");
  EXPECT_EQ(Info(w, "nn.bases")->value, "10");
  EXPECT_EQ(Info(a, "metrics.threshold")->value, "0.1");
  EXPECT_EQ(Info(w, "metrics.threshold")->value, "0.01");
  // Each rig's own keys are its own.
  EXPECT_NE(Info(a, "arm.m1"), nullptr);
  EXPECT_EQ(Info(w, "arm.m1"), nullptr);
  EXPECT_NE(Info(w, "drive.mode"), nullptr);
  EXPECT_EQ(Info(a, "drive.mode"), nullptr);
}

TEST(LoopKeysTest, ALawsKeysAreUsedByThatLawAndTheEstimatorsKeysByEveryLawWithOne) {
  ArmConfig c;
  c.SetValue("run.controller", "learning");
  EXPECT_TRUE(c.KeyInEffect("learning.gamma"));
  EXPECT_FALSE(c.KeyInEffect("adaptive.gamma"));
  EXPECT_TRUE(c.KeyInEffect("robust.dead_zone"));
  c.SetValue("run.controller", "impedance");
  EXPECT_FALSE(c.KeyInEffect("robust.dead_zone"));
  c.SetValue("run.controller", "nn");
  EXPECT_FALSE(c.KeyInEffect("nn.bases"));  // the arm's network is a grid
  c.SetValue("nn.grid", "0");
  EXPECT_TRUE(c.KeyInEffect("nn.bases"));
  const auto infos = c.KeyInfos();
  EXPECT_EQ(Info(infos, "nn.bases")->used_by, "nn; nn.grid = 0");
  EXPECT_EQ(Info(infos, "robust.dead_zone")->used_by, "adaptive, learning, nn");
}

TEST(LoopKeysTest, TheArmsOneGammaStillSetsEveryLawsWithAWarning) {
  ArmConfig c;
  const config::KeyAssignment a = c.SetValue("estimator.gamma", "0.05");
  EXPECT_THAT(a.warning, HasSubstr("key 'estimator.gamma' is deprecated: use 'adaptive.gamma', "
                                   "'learning.gamma', 'nn.gamma'"));
  for (const char* key : {"adaptive.gamma", "learning.gamma", "nn.gamma"})
    EXPECT_EQ(c.loop.laws.Number(key), 0.05) << key;
  const auto infos = c.KeyInfos();
  EXPECT_EQ(Info(infos, "estimator.gamma"), nullptr);  // not listed
  EXPECT_EQ(c.SetValue("controller_period", "0.002").key, "controller.period");
}

TEST(LoopKeysTest, AnUnknownLawIsRefusedNamingTheRegisteredOnes) {
  ArmConfig c;
  try {
    c.SetValue("run.controller", "pid");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("run.controller: 'pid' is unknown; allowed: impedance, "
                                    "adaptive, learning, nn"));
  }
}

TEST(LoopKeysTest, ALawRegisteredLaterBringsItsKeysToEveryRig) {
  ArmConfig before;
  EXPECT_FALSE(before.Keys().Has("loop_keys_test.gamma"));
  control::IntentionLaw law;
  law.name = "loop_keys_test";
  law.help = "a test's law";
  law.keys = {control::LawKey::Number("loop_keys_test.gamma", "its gain [{force}]", 0.5,
                                      config::Positive())};
  law.build = [](systems::DiagramBuilder& b, const control::LawContext& c) {
    return control::PortsOf(*b.AddSystem<control::AdaptiveEstimator>(
        "estimator", c.parameters->Number("loop_keys_test.gamma"), c.initial, c.period));
  };
  control::IntentionLawRegistry::Global().Register(law);
  WristConfig wrist;
  ASSERT_TRUE(wrist.Keys().Has("loop_keys_test.gamma"));
  EXPECT_EQ(wrist.Keys().Find("loop_keys_test.gamma")->help, "its gain [N m]");
  wrist.SetValue("run.controller", "loop_keys_test");
  wrist.SetValue("loop_keys_test.gamma", "0.25");
  EXPECT_TRUE(wrist.KeyInEffect("loop_keys_test.gamma"));
  EXPECT_NO_THROW(wrist.Validate());
  EXPECT_EQ(before.loop.laws.Number("loop_keys_test.gamma"), 0.5);  // its registered default
  EXPECT_THROW(control::IntentionLawRegistry::Global().Register(law), std::invalid_argument);
}

}  // namespace
}  // namespace forcesync::diagrams
