// Resolving a run's config for a rig: the precedence, the deprecated key spellings (accepted,
// reported once each, recorded under the new name), forbidden keys in any spelling, one key under
// two spellings in a file, where every value came from in a refusal, and the keys a run does not
// read — the same code for the arm and the wrist.

#include "study/config_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "diagrams/arm_config.h"
#include "diagrams/wrist_config.h"
#include "rigs/arm_rig.h"
#include "rigs/wrist_rig.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const rigs::ArmRig kArm;
const rigs::WristRig kWrist;

ResolvedConfig ResolveArm(const ConfigRequest& request) { return ResolveConfig(kArm, request); }
const diagrams::ArmConfig& Arm(const ResolvedConfig& r) { return diagrams::AsArm(*r.config); }

std::string Refusal(const auto& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigLoaderTest, DeprecatedSpellingsSetTheNewKeysAndWarnOnce) {
  ConfigRequest request;
  request.config_file = "run.yaml";
  request.config_text = "integrator: rk4\ncontroller:\n  period: 0.002\n";
  request.flags = {{"--duration", "duration", "3"}};
  request.sets = {"log_period=0.004", "scenario=periodic", "run.controller=learning"};
  const ResolvedConfig r = ResolveArm(request);
  EXPECT_EQ(r.config->loop.integrator, systems::IntegratorKind::kRk4);
  EXPECT_EQ(r.config->loop.controller_period, 0.002);
  EXPECT_EQ(r.config->loop.duration, 3.0);
  EXPECT_EQ(r.config->loop.log_period, 0.004);
  EXPECT_EQ(r.config->loop.scenario, diagrams::Scenario::kPeriodic);
  EXPECT_EQ(r.config->loop.law, "learning");
  EXPECT_THAT(r.warnings, ElementsAre(HasSubstr("run.yaml:1: key 'integrator' is deprecated: use "
                                                "'integrator.method'"),
                                      HasSubstr("--duration 3: key 'duration' is deprecated: use "
                                                "'run.duration'"),
                                      HasSubstr("--set log_period=0.004: key 'log_period'"),
                                      HasSubstr("--set scenario=periodic: key 'scenario'")));
  EXPECT_EQ(r.origin.at("integrator.method"), "run.yaml:1");
  EXPECT_EQ(r.origin.at("controller.period"), "run.yaml:3");
  EXPECT_EQ(r.origin.at("log.period"), "--set log_period=0.004");
  EXPECT_EQ(r.origin.count("log_period"), 0u);
  // The wrist takes the same spellings.
  ConfigRequest wrist;
  wrist.sets = {"controller_period=0.002"};
  const ResolvedConfig w = ResolveConfig(kWrist, wrist);
  EXPECT_EQ(w.config->rig_name(), "wrist");
  EXPECT_EQ(w.config->loop.controller_period, 0.002);
  EXPECT_EQ(w.warnings.size(), 1u);
}

TEST(ConfigLoaderTest, AForbiddenKeyIsRefusedInEverySpelling) {
  for (const char* set : {"scenario=periodic", "run.scenario=periodic"}) {
    ConfigRequest request;
    request.sets = {set};
    request.forbidden_keys = {"run.scenario"};
    request.forbidden_reason = "paper sets it";
    EXPECT_THAT(Refusal([&] { ResolveArm(request); }), HasSubstr("cannot be set here: paper"));
  }
}

TEST(ConfigLoaderTest, AFileMaySetAKeyOnceWhateverTheSpelling) {
  ConfigRequest request;
  request.config_file = "f.yaml";
  request.config_text = "controller_period: 0.002\ncontroller.period: 0.001\n";
  EXPECT_EQ(Refusal([&] { ResolveArm(request); }),
            "f.yaml:2: key 'controller.period' is given twice (first at line 1 as "
            "'controller_period'; both name 'controller.period')");
  // Across sources the later one wins (the documented precedence).
  request.config_text = "controller_period: 0.002\n";
  request.sets = {"controller.period=0.001"};
  EXPECT_EQ(ResolveArm(request).config->loop.controller_period, 0.001);
}

TEST(ConfigLoaderTest, PlantAnalyticIsReportedUnderTheNameItWasGiven) {
  ConfigRequest request;
  request.flags = {{"--plant", "arm.backend", "closed-form"}};
  const ResolvedConfig r = ResolveArm(request);
  EXPECT_EQ(Arm(r).arm.backend, plants::ArmBackend::kClosedForm);
  EXPECT_EQ(r.origin.at("arm.backend"), "--plant closed-form");
  request.flags = {{"--plant", "arm.backend", "mujoco"}};
  EXPECT_THAT(Refusal([&] { ResolveArm(request); }),
              HasSubstr("allowed: simbody, analytic, closed-form"));
  for (const auto& k : r.config->KeyInfos()) {
    if (k.key == "arm.backend") {
      EXPECT_EQ(k.value, "analytic");
    }
  }
}

TEST(ConfigLoaderTest, ARefusalSaysWhichKeySetWhichValue) {
  ConfigRequest request;
  request.sets = {"run.scenario=periodic", "run.controller=learning", "intention.omega=1"};
  const ResolvedConfig r = ResolveArm(request);
  const std::string e = Refusal([&] { ValidateConfig(*r.config, r.origin); });
  EXPECT_THAT(e, HasSubstr("learning.period = 6.28318530718 is out of range"));
  EXPECT_THAT(e, HasSubstr("intention.omega set by --set intention.omega=1"));
  EXPECT_THAT(e, ::testing::Not(HasSubstr("run.controller set by")));  // not in the message
  ConfigRequest k;
  k.sets = {"human.k_h=-1"};
  const ResolvedConfig rk = ResolveArm(k);
  EXPECT_EQ(Refusal([&] { ValidateConfig(*rk.config, rk.origin); }),
            "human.k_h = -1 is out of range; allowed: > 0 N/m (set by --set human.k_h=-1)");
}

TEST(ConfigLoaderTest, UnusedKeysAreTheSetKeysThisRunDoesNotRead) {
  ConfigRequest request;
  request.sets = {"run.controller=impedance",   "adaptive.gamma=0.02", "human.k_h=60",
                  "integrator.fixed_step=1e-5", "intention.omega=2",   "sensor.seed=4"};
  const ResolvedConfig r = ResolveArm(request);
  const std::vector<std::string> unused = UnusedKeys(*r.config, r.origin);
  ASSERT_EQ(unused.size(), 4u);
  EXPECT_THAT(unused[0], HasSubstr("--set adaptive.gamma=0.02: key 'adaptive.gamma' is not "
                                   "used by this run (controller impedance, scenario "
                                   "point-to-point); it is read by: adaptive"));
  EXPECT_THAT(unused[1], HasSubstr("integrator.fixed_step"));
  EXPECT_THAT(unused[1], HasSubstr("all; rk4"));
  EXPECT_THAT(unused[2], HasSubstr("intention.omega"));
  EXPECT_THAT(unused[3], HasSubstr("sensor.seed"));
  EXPECT_THAT(unused[3], HasSubstr("sensor.noise > 0"));
  ConfigRequest wrist;
  wrist.sets = {"current_mode.kp=100", "nn.gamma=0.1", "run.controller=nn"};
  const ResolvedConfig w = ResolveConfig(kWrist, wrist);
  const std::vector<std::string> wu = UnusedKeys(*w.config, w.origin);
  ASSERT_EQ(wu.size(), 1u);
  EXPECT_THAT(wu[0], HasSubstr("drive.mode = current"));
}

// The one gain of release 0.2 (estimator.gamma) sets every law's, with a warning naming them, and a
// key the rig does not have is refused naming the rig's keys.
TEST(ConfigLoaderTest, TheDeprecatedGammaSetsEveryLawsAndAnotherRigsKeyIsRefused) {
  ConfigRequest request;
  request.sets = {"estimator.gamma=0.02"};
  const ResolvedConfig r = ResolveConfig(kWrist, request);
  for (const char* key : {"adaptive.gamma", "learning.gamma", "nn.gamma"})
    EXPECT_EQ(r.config->loop.laws.Number(key), 0.02) << key;
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0], HasSubstr("key 'estimator.gamma' is deprecated: use "
                                       "'adaptive.gamma', 'learning.gamma', 'nn.gamma'"));
  request.sets = {"arm.backend=analytic"};
  EXPECT_THAT(Refusal([&] { ResolveConfig(kWrist, request); }),
              HasSubstr("unknown key 'arm.backend'"));
}

}  // namespace
}  // namespace forcesync::study
