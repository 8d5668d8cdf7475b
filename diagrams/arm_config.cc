#include "diagrams/arm_config.h"

#include <cmath>
#include <stdexcept>

#include "control/two_link_kinematics.h"
#include "diagrams/loop_keys.h"

namespace forcesync::diagrams {
namespace {

using config::AnyFinite;
using config::FormatNumber;
using config::NonNegative;
using config::Positive;
using config::PositiveOrInfinite;
using config::Require;
using C = RigConfig;

/// arm.q2 as the table shows it (ValidateRig() checks it with the IK's branch).
const char* const kStartElbowRange =
    "[0.01, pi - 0.01] rad (ik.kind = integrated: |sin arm.q2| >= sin 0.01)";

config::KeyTable<RigConfig> BuildKeys() {
  using config::NumberKey;
  const InteractionUnits u = InteractionUnits::Cartesian();
  config::KeyTable<RigConfig> t;
  loop_keys::AddRunKeys(
      &t, "simulated time [s]; 0 = the scenario's (15 s, 20 s, 2 pi/intention.omega)");
  t.Add(config::ChoiceKey<C>(
      "arm.backend",
      "arm model: Simbody, or the same equations in closed form ('closed-form' is a synonym of "
      "analytic)",
      [](C& c) -> plants::ArmBackend& { return AsArm(c).arm.backend; },
      {{"simbody", plants::ArmBackend::kSimbody},
       {"analytic", plants::ArmBackend::kClosedForm},
       {"closed-form", plants::ArmBackend::kClosedForm}}));
  auto link = [&](const char* key, const char* help, const char* unit,
                  double plants::TwoLinkArmParameters::*field) {
    t.Add(NumberKey<C>(key, help, [field](C& c) -> double& {
            return AsArm(c).arm.parameters.*field;
          }).Allowed(Positive(unit)));
  };
  link("arm.m1", "link 1 mass [kg]", "kg", &plants::TwoLinkArmParameters::m1);
  link("arm.m2", "link 2 mass [kg]", "kg", &plants::TwoLinkArmParameters::m2);
  link("arm.l1", "link 1 length [m]", "m", &plants::TwoLinkArmParameters::l1);
  link("arm.l2", "link 2 length [m]", "m", &plants::TwoLinkArmParameters::l2);
  t.Add(NumberKey<C>("arm.lc1", "joint 1 to COM 1 [m]", [](C& c) -> double& {
          return AsArm(c).arm.parameters.lc1;
        }).Allowed("(0, arm.l1] m"));
  t.Add(NumberKey<C>("arm.lc2", "joint 2 to COM 2 [m]", [](C& c) -> double& {
          return AsArm(c).arm.parameters.lc2;
        }).Allowed("(0, arm.l2] m"));
  link("arm.I1", "link 1 inertia about its COM [kg m^2]", "kg m^2",
       &plants::TwoLinkArmParameters::I1);
  link("arm.I2", "link 2 inertia about its COM [kg m^2]", "kg m^2",
       &plants::TwoLinkArmParameters::I2);
  t.Add(NumberKey<C>("arm.q1", "initial joint 1 angle [rad]", [](C& c) -> double& {
          return AsArm(c).arm.initial_q[0];
        }).Allowed(AnyFinite("rad")));
  t.Add(NumberKey<C>("arm.q2",
                     "initial joint 2 angle [rad] (elbow; the start pose must be non-singular)",
                     [](C& c) -> double& { return AsArm(c).arm.initial_q[1]; })
            .Allowed(kStartElbowRange));
  loop_keys::AddHumanKeys(&t, u);
  auto p2p = [](const C& c) {
    return c.loop.scenario == Scenario::kPointToPoint && c.loop.intention_csv.empty();
  };
  auto sine = [](const C& c) { return c.PeriodicIntention(); };
  t.Add(NumberKey<C>("intention.target", "point-to-point intention x_h [m]",
                     [](C& c) -> double& { return AsArm(c).target; })
            .Allowed(AnyFinite("m"))
            .When("point-to-point", p2p));
  t.Add(NumberKey<C>("intention.mean", "periodic/arbitrary intention centre [m]",
                     [](C& c) -> double& { return AsArm(c).mean; })
            .Allowed(AnyFinite("m"))
            .When("periodic, arbitrary", sine));
  t.Add(NumberKey<C>("intention.amplitude", "periodic/arbitrary amplitude [m]",
                     [](C& c) -> double& { return AsArm(c).amplitude; })
            .Allowed(AnyFinite("m"))
            .When("periodic, arbitrary", sine));
  // ω also sets the arbitrary run's length and the learning period when they are 0, so it is read
  // in every scenario where one of those is.
  t.Add(NumberKey<C>("intention.omega",
                     "periodic/arbitrary angular frequency [rad/s] (sets the arbitrary run's "
                     "length and the learning period when they are 0)",
                     [](C& c) -> double& { return AsArm(c).omega; })
            .Allowed(Positive("rad/s"))
            .When("periodic, arbitrary", sine));
  loop_keys::AddIntentionCsvKey(&t, u);
  loop_keys::AddSensorKeys(&t, u, "force");
  loop_keys::AddImpedanceKeys(&t, u);
  loop_keys::AddLawKeys(&t, u);
  loop_keys::AddShaperKey(&t);
  t.Add(config::ChoiceKey<C>("ik.kind", "inverse kinematics",
                             [](C& c) -> InverseKinematicsKind& { return AsArm(c).ik_kind; },
                             {{"closed-form", InverseKinematicsKind::kClosedForm},
                              {"integrated", InverseKinematicsKind::kIntegrated}}));
  t.Add(NumberKey<C>("inner.alpha", "inner loop alpha [1/s]", [](C& c) -> double& {
          return AsArm(c).alpha;
        }).Allowed(Positive("1/s")));
  for (int i = 0; i < 2; ++i)
    t.Add(NumberKey<C>("inner.K" + std::to_string(i + 1),
                       "inner loop gain K" + std::to_string(i + 1) + " [N m s/rad]",
                       [i](C& c) -> double& { return AsArm(c).K[i]; })
              .Allowed(Positive("N m s/rad")));
  for (int i = 0; i < 3; ++i)
    t.Add(NumberKey<C>("inner.Gamma" + std::to_string(i + 1),
                       "inner loop adaptation gain Gamma" + std::to_string(i + 1),
                       [i](C& c) -> double& { return AsArm(c).Gamma[i]; })
              .Allowed(NonNegative()));
  t.Add(NumberKey<C>("robust.inner_sigma",
                     "sigma-modification [1/s] of the inner loop's (7); 0 = off",
                     [](C& c) -> double& { return AsArm(c).inner_sigma; })
            .Allowed(NonNegative("1/s")));
  t.Add(NumberKey<C>("robust.inner_upsilon_max",
                     "projection |upsilon_hat_i| <= max in (7); inf = off",
                     [](C& c) -> double& { return AsArm(c).inner_upsilon_max; })
            .Allowed(PositiveOrInfinite("")));
  loop_keys::AddIntegratorKeys(&t);
  loop_keys::AddMonitorKeys(&t, u);
  loop_keys::AddMetricsKeys(&t, u);
  return t;
}

}  // namespace

const ArmConfig& AsArm(const RigConfig& config) {
  if (const auto* arm = dynamic_cast<const ArmConfig*>(&config)) return *arm;
  throw std::invalid_argument("a config of the rig '" + std::string(config.rig_name()) +
                              "' where the arm's was expected");
}

ArmConfig& AsArm(RigConfig& config) {
  return const_cast<ArmConfig&>(AsArm(static_cast<const RigConfig&>(config)));
}

ArmConfig::ArmConfig() {
  // Section 5.1's values; the laws' defaults (γ = 0.01 for every law, the recipe's network) are
  // the arm's already.
  loop.human = {1.0, 50.0, 0.4, 0.1, 0.0};
  loop.m_d = 1.5;  // not given by the paper (docs/controller_recipe.md §4 stage 1)
  loop.c_d = 150.0;
  loop.g_d = 0.0;
  loop.integrator = systems::IntegratorKind::kCvodeAdams;
  loop.settings = DefaultIntegratorSettings();
  loop.metrics_threshold = 0.1;
}

systems::IntegratorSettings ArmConfig::DefaultIntegratorSettings() {
  // Between two controller ticks the arm is driven by a held torque and the limb's smooth force:
  // after each event CVODE can take the whole 1 ms tick in one or two steps. rtol 1e-4 with a first
  // step of one tick reproduces every figure of the RK4 reference (docs/controller_recipe.md §8) to
  // 1e-4 relative at ≈ 2.5 right-hand sides per tick; rtol 1e-6 needs ≈ 7.
  systems::IntegratorSettings s;
  s.rtol = 1e-4;
  s.atol = 1e-6;
  s.initial_step = 1e-3;
  s.fixed_step = 1e-4;
  return s;
}

const config::KeyTable<RigConfig>& ArmConfig::Keys() const {
  static KeyTableCache cache(&BuildKeys);
  return cache.Get();
}

double ArmConfig::EffectiveDuration() const {
  if (loop.duration > 0) return loop.duration;
  switch (loop.scenario) {
    case Scenario::kPointToPoint:
      return 15.0;
    case Scenario::kPeriodic:
      return 20.0;
    case Scenario::kArbitrary:
      return IntentionPeriod();
  }
  return 15.0;
}

std::string ArmConfig::DurationSource() const {
  if (loop.duration > 0 || loop.scenario != Scenario::kArbitrary)
    return RigConfig::DurationSource();
  return "run.duration = 0: the arbitrary scenario's one period 2 pi/intention.omega, "
         "intention.omega = " +
         FormatNumber(omega) + " rad/s";
}

std::string ArmConfig::DurationKey() const {
  return loop.duration > 0 || loop.scenario != Scenario::kArbitrary ? "run.duration"
                                                                    : "intention.omega";
}

double ArmConfig::IntentionPeriod() const { return 2.0 * std::numbers::pi / omega; }

std::string ArmConfig::IntentionPeriodSource() const {
  return "2 pi/intention.omega = " + FormatNumber(IntentionPeriod()) +
         " s with intention.omega = " + FormatNumber(omega) + " rad/s";
}

double ArmConfig::StartPosition() const {
  const plants::TwoLinkArmParameters& p = arm.parameters;
  const double q1 = arm.initial_q[0], q2 = arm.initial_q[1];
  return p.l1 * std::cos(q1) + p.l2 * std::cos(q1 + q2);
}

IntentionSpec ArmConfig::Intention() const {
  IntentionSpec spec;
  if (!loop.intention_csv.empty()) {
    spec.kind = IntentionSpec::Kind::kCsv;
    spec.csv_path = loop.intention_csv;
  } else if (loop.scenario == Scenario::kPointToPoint) {
    spec.kind = IntentionSpec::Kind::kConstant;
    spec.target = target;
  } else {
    spec.kind = IntentionSpec::Kind::kSine;
    spec.mean = mean;
    spec.amplitude = amplitude;
    spec.omega = omega;
  }
  return spec;
}

bool ArmConfig::ModifiedLaws() const {
  return RigConfig::ModifiedLaws() || inner_sigma != 0.0 || !std::isinf(inner_upsilon_max);
}

void ArmConfig::ValidateRig() const {
  Require(arm.parameters.lc1 > 0 && arm.parameters.lc1 <= arm.parameters.l1, "arm.lc1",
          arm.parameters.lc1, "(0, arm.l1 = " + FormatNumber(arm.parameters.l1) + "] m");
  Require(arm.parameters.lc2 > 0 && arm.parameters.lc2 <= arm.parameters.l2, "arm.lc2",
          arm.parameters.lc2, "(0, arm.l2 = " + FormatNumber(arm.parameters.l2) + "] m");
  ValidateStartPose();
  try {
    arm.parameters.Validate();
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("arm: ") + e.what());
  }
}

void ArmConfig::ValidateStartPose() const {
  const double q1 = arm.initial_q[0], q2 = arm.initial_q[1];
  // Both IKs divide by sin q2 (J is singular when the arm is stretched or folded).
  const double margin = kStartPoseSingularityMargin;
  const std::string q2_text = "arm.q2 = " + FormatNumber(q2) + " rad";
  if (ik_kind == InverseKinematicsKind::kIntegrated) {
    if (!(std::abs(std::sin(q2)) >= std::sin(margin)))
      throw std::invalid_argument(
          q2_text + " is out of range; allowed: |sin arm.q2| >= " + FormatNumber(std::sin(margin)) +
          " (the start pose is singular: the arm is stretched or folded)");
    return;
  }
  if (!(q2 >= margin && q2 <= std::numbers::pi - margin))
    throw std::invalid_argument(
        q2_text + " is out of range; allowed: [" + FormatNumber(margin) + ", pi - " +
        FormatNumber(margin) +
        "] rad: the closed-form inverse kinematics (ik.kind = closed-form) takes the elbow-up "
        "branch 0 < q2 < pi, and the start pose must be away from the singular stretched (q2 = "
        "0) and folded (q2 = pi) poses");
  // The controller starts from the IK of the start tip position: it must give back this pose.
  const control::TwoLinkKinematics kinematics({arm.parameters.l1, arm.parameters.l2}, "arm");
  const Eigen::Vector2d tip =
      kinematics.ForwardKinematics(control::TwoLinkKinematics::TrigOf(arm.initial_q));
  Eigen::Vector2d q_ik;
  if (!kinematics.InverseKinematics(tip, control::ElbowBranch::kPositive, 0.0, &q_ik))
    throw std::invalid_argument("arm.q2 = " + FormatNumber(q2) +
                                " rad is out of range: the start tip position is not reachable");
  if (!(std::abs(q_ik[0] - q1) <= 1e-9 * (1.0 + std::abs(q1))))
    throw std::invalid_argument(
        "arm.q1 = " + FormatNumber(q1) +
        " rad is out of range: the closed-form inverse kinematics gives q1 = " +
        FormatNumber(q_ik[0]) +
        " rad for the same tip position (an angle 2 pi away); allowed: the pose the IK returns, "
        "here arm.q1 = " +
        FormatNumber(q_ik[0]));
}

}  // namespace forcesync::diagrams
