#include "diagrams/wrist_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "control/rbf_estimator.h"

namespace forcesync::diagrams {
namespace {

std::string Refusal(const WristConfig& c) {
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string SetRefusal(WristConfig& c, const std::string& key, const std::string& value) {
  try {
    c.SetValue(key, value);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(WristConfigTest, DefaultsAreThePapersExperimentValues) {
  const WristConfig c;
  EXPECT_NO_THROW(c.Validate());
  EXPECT_EQ(c.loop.m_d, 0.01);
  EXPECT_EQ(c.loop.c_d, 0.8);
  EXPECT_EQ(c.loop.g_d, 0.0);
  EXPECT_EQ(c.loop.laws.Number("adaptive.gamma"), 0.06);
  EXPECT_EQ(c.loop.laws.Number("learning.gamma"), 0.36);
  EXPECT_EQ(c.loop.laws.Number("nn.gamma"), 0.01);
  EXPECT_EQ(c.period, 12.6);
  EXPECT_EQ(control::EffectiveLearningPeriod(c.LawContextOf()), 12.6);
  EXPECT_EQ(c.loop.controller_period, 1e-3);
  EXPECT_NEAR(c.target_angle, 25.0 * std::numbers::pi / 180.0, 1e-15);
  // NN: p = 10 Gaussians, μ_i = 0, η_i = 1 (on the raw joint-space input).
  const control::RbfNetwork n = control::RbfNetworkOf(c.loop.laws);
  ASSERT_EQ(n.centres.size(), 10u);
  for (const auto& mu : n.centres) EXPECT_TRUE(mu.isZero());
  EXPECT_EQ(n.widths, std::vector<double>{1.0});
  EXPECT_EQ(n.scaling.f_scale, 1.0);
  EXPECT_EQ(n.scaling.x_scale, 1.0);
  EXPECT_EQ(n.scaling.xdot_scale, 1.0);
  EXPECT_EQ(n.scaling.x_center, 0.0);
  EXPECT_TRUE(n.constant_basis);
  EXPECT_TRUE(c.loop.sensor.ideal());
  EXPECT_EQ(c.drive_mode, hardware::epos2::Epos2Mode::kPosition);
}

TEST(WristConfigTest, DriveDefaultsAreTunedOnTheDefaultJoint) {
  const WristConfig c;
  const auto tuned = plants::Epos2MotionRegulatorSettings::Tuned(
      c.TotalJointInertia(), c.joint_friction, c.motor.JointTorquePerAmpere(),
      2 * std::numbers::pi * 10, 2 * std::numbers::pi * 20, 6.0);
  EXPECT_EQ(c.motion_regulator.position_kp, tuned.position_kp);
  EXPECT_EQ(c.motion_regulator.position_ki, tuned.position_ki);
  EXPECT_EQ(c.motion_regulator.position_kd, tuned.position_kd);
  EXPECT_EQ(c.motion_regulator.velocity_kp, tuned.velocity_kp);
  EXPECT_EQ(c.motion_regulator.velocity_ki, tuned.velocity_ki);
  EXPECT_EQ(c.motion_regulator.velocity_feedforward, tuned.velocity_feedforward);
  EXPECT_EQ(c.motion_regulator.acceleration_feedforward, tuned.acceleration_feedforward);
  EXPECT_EQ(c.motion_regulator.current_limit, 6.0);
  EXPECT_EQ(c.current_regulator.period, 1e-4);
  EXPECT_EQ(c.motion_regulator.period, 1e-3);
  EXPECT_DOUBLE_EQ(c.current_regulator.kp, c.motor.inductance * 2 * std::numbers::pi * 1000);
  // The controller's own joint model in current mode is the simulated joint.
  EXPECT_EQ(c.computed_torque.inertia, c.TotalJointInertia());
  EXPECT_EQ(c.computed_torque.viscous_friction, c.joint_friction);
  EXPECT_EQ(c.computed_torque.torque_per_ampere, c.motor.JointTorquePerAmpere());
}

TEST(WristConfigTest, ScenariosGiveTheirIntentionStartAndDuration) {
  WristConfig c;
  IntentionSpec spec = c.Intention();
  EXPECT_EQ(spec.kind, IntentionSpec::Kind::kMinimumJerk);
  EXPECT_EQ(spec.start, 0.0);
  EXPECT_EQ(spec.target, c.target_angle);
  EXPECT_EQ(spec.t0, 0.0);
  EXPECT_EQ(spec.t1, 2.0);
  EXPECT_EQ(c.StartPosition(), 0.0);
  EXPECT_EQ(c.EffectiveDuration(), 12.0);
  c.loop.scenario = Scenario::kPeriodic;
  spec = c.Intention();
  EXPECT_EQ(spec.kind, IntentionSpec::Kind::kReciprocatingMinimumJerk);
  EXPECT_EQ(spec.start, c.angle1);
  EXPECT_EQ(spec.target, c.angle2);
  EXPECT_EQ(spec.period, 12.6);
  EXPECT_EQ(spec.stroke, c.stroke_duration);
  EXPECT_EQ(c.StartPosition(), c.angle1);
  EXPECT_DOUBLE_EQ(c.EffectiveDuration(), 6 * 12.6);
  c.loop.scenario = Scenario::kArbitrary;
  EXPECT_EQ(c.EffectiveDuration(), 12.6);
  c.loop.duration = 3.0;
  EXPECT_EQ(c.EffectiveDuration(), 3.0);
  c.loop.intention_csv = "recorded.csv";
  EXPECT_EQ(c.Intention().kind, IntentionSpec::Kind::kCsv);
  EXPECT_EQ(c.Intention().csv_path, "recorded.csv");
}

TEST(WristConfigTest, EachLawHasItsGamma) {
  WristConfig c;
  c.loop.law = "impedance";
  EXPECT_EQ(c.law().gamma_key, "");
  for (const auto& [law, gamma] :
       {std::pair{"adaptive", 0.06}, std::pair{"learning", 0.36}, std::pair{"nn", 0.01}}) {
    c.loop.law = law;
    EXPECT_EQ(c.law().gamma_key, std::string(law) + ".gamma");
    EXPECT_EQ(c.loop.laws.Number(c.law().gamma_key), gamma) << law;
  }
}

TEST(WristConfigTest, EveryKeyRoundTripsThroughItsText) {
  WristConfig c;
  const auto keys = c.KeyInfos();
  std::set<std::string> names;
  for (const auto& k : keys) {
    EXPECT_TRUE(names.insert(k.key).second) << "duplicate key " << k.key;
    EXPECT_FALSE(k.help.empty()) << k.key;
    WristConfig copy = c;
    EXPECT_NO_THROW(copy.SetValue(k.key, k.value)) << k.key << " = " << k.value;
    const auto again = copy.KeyInfos();
    for (size_t i = 0; i < keys.size(); ++i) EXPECT_EQ(again[i].value, keys[i].value) << k.key;
  }
  for (const char* key : {"drive.mode", "human.k_h", "adaptive.gamma", "learning.gamma", "nn.gamma",
                          "nn.bases", "intention.period", "sensor.noise", "drive.latency",
                          "current_mode.kp", "metrics.threshold"})
    EXPECT_TRUE(names.count(key)) << key;
}

TEST(WristConfigTest, SetValueParsesAndRefusesNamingTheKey) {
  WristConfig c;
  c.SetValue("drive.mode", "velocity");
  EXPECT_EQ(c.drive_mode, hardware::epos2::Epos2Mode::kVelocity);
  EXPECT_EQ(c.SetValue("run.scenario", "periodic").key, "run.scenario");
  const config::KeyAssignment old = c.SetValue("controller", "learning");  // the 0.1 spelling
  EXPECT_EQ(old.key, "run.controller");
  EXPECT_NE(old.warning.find("deprecated: use 'run.controller'"), std::string::npos) << old.warning;
  c.SetValue("human.k_h", "3.5");
  c.SetValue("nn.bases", "4");
  c.SetValue("nn.constant_basis", "false");
  c.SetValue("learning.seed", "constant");
  c.SetValue("sensor.seed", "7");
  EXPECT_EQ(c.loop.scenario, Scenario::kPeriodic);
  EXPECT_EQ(c.loop.law, "learning");
  EXPECT_EQ(c.loop.human.k_h, 3.5);
  EXPECT_EQ(control::RbfNetworkOf(c.loop.laws).centres.size(), 4u);
  EXPECT_FALSE(c.loop.laws.Flag("nn.constant_basis"));
  EXPECT_EQ(c.loop.laws.Text("learning.seed"), "constant");
  EXPECT_EQ(c.loop.sensor.seed, 7u);

  const WristConfig before = c;
  EXPECT_NE(SetRefusal(c, "human.kh", "1").find("unknown key 'human.kh'; known keys: run.scenario"),
            std::string::npos);
  EXPECT_NE(SetRefusal(c, "human.k_h", "stiff").find("human.k_h: 'stiff' is not a number"),
            std::string::npos);
  EXPECT_NE(SetRefusal(c, "drive.mode", "torque").find("'torque' is unknown"), std::string::npos);
  EXPECT_NE(SetRefusal(c, "nn.bases", "-2")
                .find("nn.bases = -2 is out of range; allowed: a whole number from 1 to 1024"),
            std::string::npos);
  EXPECT_EQ(c.loop.human.k_h, before.loop.human.k_h);
  EXPECT_EQ(c.drive_mode, before.drive_mode);
}

TEST(WristConfigTest, ValidateRefusesNamingKeyValueAndRange) {
  WristConfig c;
  c.loop.human.k_h = 0.0;
  EXPECT_NE(Refusal(c).find("human.k_h = 0 is out of range; allowed: > 0"), std::string::npos)
      << Refusal(c);
  c = {};
  c.stroke_duration = 7.0;
  EXPECT_NE(Refusal(c).find("intention.stroke = 7 is out of range; allowed: (0, intention.period "
                            "/ 2 = 6.3] s"),
            std::string::npos)
      << Refusal(c);
  c = {};
  c.motion_regulator.offset = 1e-3;
  EXPECT_NE(Refusal(c).find("drive.latency = 0.001 is out of range"), std::string::npos)
      << Refusal(c);
  c = {};
  c.motor.efficiency = 1.1;
  EXPECT_NE(Refusal(c).find("motor.efficiency = 1.1"), std::string::npos) << Refusal(c);
  c = {};
  c.current_regulator.period = 2e-3;
  EXPECT_NE(Refusal(c).find("drive.current_period = 0.002"), std::string::npos) << Refusal(c);
  c = {};
  c.loop.law = "learning";
  c.loop.laws.SetNumber("learning.period", 12.6005);
  EXPECT_NE(Refusal(c).find("learning.period = 12.6005 is out of range; allowed: a whole number "
                            "of controller periods"),
            std::string::npos)
      << Refusal(c);
  c = {};
  c.loop.laws.SetNumber("nn.bases", 0);
  EXPECT_NE(Refusal(c).find("nn.bases = 0"), std::string::npos) << Refusal(c);
  c = {};
  c.motion_regulator.position_kp = -1.0;
  EXPECT_NE(Refusal(c).find("drive.position_kp = -1"), std::string::npos) << Refusal(c);
  c = {};
  c.loop.laws.SetNumber("adaptive.gamma", std::nan(""));
  EXPECT_NE(Refusal(c).find("adaptive.gamma = nan"), std::string::npos) << Refusal(c);
  c = {};
  c.loop.settings.rtol = -1.0;
  EXPECT_NE(Refusal(c).find("integrator.rtol = -1 is out of range; allowed: [1e-12, 1)"),
            std::string::npos)
      << Refusal(c);
  c = {};
  c.loop.settings.max_steps = 0;  // not a key: the integrator's own check
  EXPECT_NE(Refusal(c).find("integrator: "), std::string::npos) << Refusal(c);
  c = {};
  c.current_regulator.period = 1e-9;  // 1e9 ticks per simulated second
  EXPECT_NE(Refusal(c).find("drive.current_period = 1e-09 is out of range; allowed: [1e-6, "
                            "controller.period = 0.001] s"),
            std::string::npos)
      << Refusal(c);
  c = {};
  c.loop.law = "learning";
  c.loop.scenario = Scenario::kPeriodic;
  c.loop.laws.SetNumber("learning.period", 6.3);  // half the intention's period
  EXPECT_NE(Refusal(c).find("learning.period = 6.3 is out of range; allowed: 0 (the intention's "
                            "period) or a whole multiple of the intention's period, "
                            "intention.period = 12.6 s"),
            std::string::npos)
      << Refusal(c);
  c.loop.laws.SetNumber("learning.period", 25.2);
  EXPECT_EQ(Refusal(c), "");
}

}  // namespace
}  // namespace forcesync::diagrams
