#include "diagrams/paper_loop_config.h"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

#include "diagrams/config_keys.h"

namespace forcesync::diagrams {
namespace {

using config_keys::Format;
using config_keys::IntegratorEntries;
using config_keys::ParseBool;
using config_keys::ParseCount;
using config_keys::ParseNumber;
using config_keys::Require;
using Entry = config_keys::Entry<PaperLoopConfig>;

/// arm.q2 as the table shows it (Validate() checks it with the IK's branch).
const char* const kStartElbowRange =
    "[0.01, pi - 0.01] rad (ik.kind = integrated: |sin arm.q2| >= sin 0.01)";

control::LearningSeed ParseSeed(std::string_view key, std::string_view text) {
  return config_keys::ParseLearningSeed(key, text);
}

std::string_view SeedName(control::LearningSeed s) { return config_keys::LearningSeedName(s); }

Entry Number(const char* key, const char* help, double PaperLoopConfig::*member) {
  return config_keys::Number(key, help, member);
}

template <class Get>
Entry NumberAt(const char* key, const char* help, Get get) {
  return config_keys::NumberAt<PaperLoopConfig>(key, help, get);
}

const std::vector<Entry>& Table() {
  using C = PaperLoopConfig;
  using config_keys::AnyFinite;
  using config_keys::Bit;
  using config_keys::Closed;
  using config_keys::kEstimatorControllers;
  using config_keys::NonNegative;
  using config_keys::Positive;
  static const std::vector<Entry> table = [] {
    auto p2p = [](const C& c) {
      return c.scenario == Scenario::kPointToPoint && c.intention_csv.empty();
    };
    auto sine = [](const C& c) {
      return c.scenario != Scenario::kPointToPoint && c.intention_csv.empty();
    };
    auto rk4 = [](const C& c) { return c.integrator == systems::IntegratorKind::kRk4; };
    auto error_controlled = [](const C& c) {
      return c.integrator != systems::IntegratorKind::kRk4;
    };
    const config_keys::ControllerSet learning = Bit(Controller::kLearning);
    const config_keys::ControllerSet nn = Bit(Controller::kNn);
    std::vector<Entry> t;
    t.push_back(Entry{
        "run.scenario", "the case of the study (the intention x_h(t))",
        [](const C& c) { return std::string(ToString(c.scenario)); },
        [](C& c, std::string_view, std::string_view v) {
          c.scenario = ParseScenario(v);
        }}.Allowed("point-to-point | periodic | arbitrary"));
    t.push_back(Entry{
        "run.controller",
        "the controller: damping control or a law of the rest "
        "position",
        [](const C& c) { return std::string(ToString(c.controller)); },
        [](C& c, std::string_view, std::string_view v) {
          c.controller = ParseController(v);
        }}.Allowed("impedance | adaptive | learning | nn"));
    config_keys::Interval duration = Closed(1e-6, 1e6, "s");
    duration.allow_zero = true;
    t.push_back(Number("run.duration",
                       "simulated time [s]; 0 = the scenario's (15 s, 20 s, 2 pi/intention.omega)",
                       &C::duration)
                    .Allowed(duration));
    t.push_back(
        Number("controller.period", "controller sample period dt [s]", &C::controller_period)
            .Allowed(Closed(1e-6, 0.1, "s")));
    t.push_back(Number("log.period", "trajectory row period [s] (rows are bounded: --max-rows)",
                       &C::log_period)
                    .Allowed(Positive("s")));
    t.push_back(config_keys::PlotsRendererEntry<C>());
    t.push_back(Entry{
        "arm.backend",
        "arm model: Simbody, or the same equations in closed form ('closed-form' is a "
        "synonym of analytic)",
        [](const C& c) {
          return std::string(c.arm.backend == plants::ArmBackend::kSimbody ? "simbody"
                                                                           : "analytic");
        },
        [](C& c, std::string_view k, std::string_view v) {
          if (v == "simbody")
            c.arm.backend = plants::ArmBackend::kSimbody;
          else if (v == "analytic" || v == "closed-form")
            c.arm.backend = plants::ArmBackend::kClosedForm;
          else
            throw std::invalid_argument(std::string(k) + ": '" + std::string(v) +
                                        "' is unknown; allowed: simbody, analytic (or "
                                        "closed-form)");
        }}.Allowed("simbody | analytic"));
    t.push_back(NumberAt("arm.m1", "link 1 mass [kg]", [](C& c) -> double& {
                  return c.arm.parameters.m1;
                }).Allowed(Positive("kg")));
    t.push_back(NumberAt("arm.m2", "link 2 mass [kg]", [](C& c) -> double& {
                  return c.arm.parameters.m2;
                }).Allowed(Positive("kg")));
    t.push_back(NumberAt("arm.l1", "link 1 length [m]", [](C& c) -> double& {
                  return c.arm.parameters.l1;
                }).Allowed(Positive("m")));
    t.push_back(NumberAt("arm.l2", "link 2 length [m]", [](C& c) -> double& {
                  return c.arm.parameters.l2;
                }).Allowed(Positive("m")));
    t.push_back(NumberAt("arm.lc1", "joint 1 to COM 1 [m]", [](C& c) -> double& {
                  return c.arm.parameters.lc1;
                }).Allowed("(0, arm.l1] m"));
    t.push_back(NumberAt("arm.lc2", "joint 2 to COM 2 [m]", [](C& c) -> double& {
                  return c.arm.parameters.lc2;
                }).Allowed("(0, arm.l2] m"));
    t.push_back(NumberAt("arm.I1", "link 1 inertia about its COM [kg m^2]", [](C& c) -> double& {
                  return c.arm.parameters.I1;
                }).Allowed(Positive("kg m^2")));
    t.push_back(NumberAt("arm.I2", "link 2 inertia about its COM [kg m^2]", [](C& c) -> double& {
                  return c.arm.parameters.I2;
                }).Allowed(Positive("kg m^2")));
    t.push_back(NumberAt("arm.q1", "initial joint 1 angle [rad]", [](C& c) -> double& {
                  return c.arm.initial_q[0];
                }).Allowed(AnyFinite("rad")));
    t.push_back(NumberAt("arm.q2",
                         "initial joint 2 angle [rad] (elbow; the start pose must be "
                         "non-singular)",
                         [](C& c) -> double& { return c.arm.initial_q[1]; })
                    .Allowed(kStartElbowRange));
    t.push_back(
        Number("human.c_h", "limb damping c_h [N s/m]", &C::c_h).Allowed(NonNegative("N s/m")));
    t.push_back(Number("human.k_h", "limb stiffness k_h [N/m]", &C::k_h).Allowed(Positive("N/m")));
    t.push_back(
        Number("human.k1", "uncertainty coefficient k1 [N/m]", &C::k1).Allowed(NonNegative("N/m")));
    t.push_back(Number("human.k2", "uncertainty coefficient k2 [N s/m]", &C::k2)
                    .Allowed(NonNegative("N s/m")));
    t.push_back(Number("intention.target", "point-to-point intention x_h [m]", &C::target)
                    .Allowed(AnyFinite("m"))
                    .When("point-to-point", p2p));
    t.push_back(Number("intention.mean", "periodic/arbitrary intention centre [m]", &C::mean)
                    .Allowed(AnyFinite("m"))
                    .When("periodic, arbitrary", sine));
    t.push_back(Number("intention.amplitude", "periodic/arbitrary amplitude [m]", &C::amplitude)
                    .Allowed(AnyFinite("m"))
                    .When("periodic, arbitrary", sine));
    t.push_back(Number("intention.omega",
                       "periodic/arbitrary angular frequency [rad/s] (sets the arbitrary run's "
                       "length and the learning period when they are 0)",
                       &C::omega)
                    .Allowed(Positive("rad/s"))
                    .When("periodic, arbitrary", sine));
    t.push_back(
        Number("impedance.m_d", "impedance mass m_d [kg]", &C::m_d).Allowed(Positive("kg")));
    t.push_back(Number("impedance.c_d", "impedance damping c_d [N s/m]", &C::c_d)
                    .Allowed(Positive("N s/m")));
    t.push_back(Number("impedance.g_d", "impedance stiffness g_d [N/m]", &C::g_d)
                    .Allowed(NonNegative("N/m")));
    t.push_back(Number("estimator.gamma", "adaptation/learning gain gamma", &C::gamma)
                    .Allowed(Positive())
                    .For(kEstimatorControllers));
    t.push_back(Number("learning.period",
                       "learning period T [s]; 0 = 2 pi/intention.omega; a whole number of "
                       "controller.period",
                       &C::learning_period)
                    .Allowed(NonNegative("s"))
                    .For(learning));
    t.push_back(Entry{
        "learning.seed", "first-period seed of the learning memory",
        [](const C& c) { return std::string(SeedName(c.learning_seed)); },
        [](C& c, std::string_view k, std::string_view v) { c.learning_seed = ParseSeed(k, v); }}
                    .Allowed("impedance | constant | zero")
                    .For(learning));
    t.push_back(NumberAt("nn.f_scale", "RBF input scale of f [N]",
                         [](C& c) -> double& { return c.network.scaling.f_scale; })
                    .Allowed(Positive("N"))
                    .For(nn));
    t.push_back(NumberAt("nn.x_center", "RBF input centre of x [m]",
                         [](C& c) -> double& { return c.network.scaling.x_center; })
                    .Allowed(AnyFinite("m"))
                    .For(nn));
    t.push_back(NumberAt("nn.x_scale", "RBF input scale of x [m]",
                         [](C& c) -> double& { return c.network.scaling.x_scale; })
                    .Allowed(Positive("m"))
                    .For(nn));
    t.push_back(NumberAt("nn.xdot_scale", "RBF input scale of xdot [m/s]",
                         [](C& c) -> double& { return c.network.scaling.xdot_scale; })
                    .Allowed(Positive("m/s"))
                    .For(nn));
    t.push_back(Number("nn.width", "RBF width eta (normalised units)", &C::nn_width)
                    .Allowed(Positive())
                    .For(nn));
    t.push_back(NumberAt("nn.epsilon", "robust term epsilon of (21) [m]",
                         [](C& c) -> double& { return c.network.epsilon; })
                    .Allowed(NonNegative("m"))
                    .For(nn));
    t.push_back(Entry{
        "nn.constant_basis", "add the constant basis s_0 = 1",
        [](const C& c) { return std::string(c.network.constant_basis ? "true" : "false"); },
        [](C& c, std::string_view k, std::string_view v) {
          c.network.constant_basis = ParseBool(k, v);
        }}.Allowed("true | false")
                    .For(nn));
    t.push_back(Entry{
        "intention.csv", "recorded intention, CSV 't,x_h' (replaces the scenario's curve)",
        [](const C& c) { return c.intention_csv; },
        [](C& c, std::string_view, std::string_view v) {
          c.intention_csv = std::string(v);
        }}.Allowed("a file path, or empty"));
    for (Entry& e : config_keys::SensorEntries<C>(
             {"force sensor bias [N]", "force sensor noise standard deviation [N]",
              "force sensor noise seed", "force sensor delay [controller ticks]", "N"}))
      t.push_back(std::move(e));
    t.push_back(
        Number("shaper.omega", "reference shaper natural frequency [rad/s]", &C::shaper_omega)
            .Allowed(Positive("rad/s")));
    t.push_back(Entry{
        "ik.kind", "inverse kinematics",
        [](const C& c) {
          return std::string(c.ik_kind == InverseKinematicsKind::kClosedForm ? "closed-form"
                                                                             : "integrated");
        },
        [](C& c, std::string_view k, std::string_view v) {
          if (v == "closed-form")
            c.ik_kind = InverseKinematicsKind::kClosedForm;
          else if (v == "integrated")
            c.ik_kind = InverseKinematicsKind::kIntegrated;
          else
            throw std::invalid_argument(std::string(k) + ": '" + std::string(v) +
                                        "' is unknown; allowed: closed-form, integrated");
        }}.Allowed("closed-form | integrated"));
    t.push_back(
        Number("inner.alpha", "inner loop alpha [1/s]", &C::alpha).Allowed(Positive("1/s")));
    t.push_back(NumberAt("inner.K1", "inner loop gain K1 [N m s/rad]", [](C& c) -> double& {
                  return c.K[0];
                }).Allowed(Positive("N m s/rad")));
    t.push_back(NumberAt("inner.K2", "inner loop gain K2 [N m s/rad]", [](C& c) -> double& {
                  return c.K[1];
                }).Allowed(Positive("N m s/rad")));
    t.push_back(NumberAt("inner.Gamma1", "inner loop adaptation gain Gamma1", [](C& c) -> double& {
                  return c.Gamma[0];
                }).Allowed(NonNegative()));
    t.push_back(NumberAt("inner.Gamma2", "inner loop adaptation gain Gamma2", [](C& c) -> double& {
                  return c.Gamma[1];
                }).Allowed(NonNegative()));
    t.push_back(NumberAt("inner.Gamma3", "inner loop adaptation gain Gamma3", [](C& c) -> double& {
                  return c.Gamma[2];
                }).Allowed(NonNegative()));
    t.push_back(Entry{
        "integrator.method", "the integration method",
        [](const C& c) { return std::string(systems::IntegratorKindName(c.integrator)); },
        [](C& c, std::string_view, std::string_view v) {
          c.integrator = systems::ParseIntegratorKind(v);
        }}.Allowed("cvode-adams | cvode-bdf | dopri5 | rk4"));
    for (Entry& e : IntegratorEntries<C>(&C::settings, "cvode-adams, cvode-bdf, dopri5",
                                         error_controlled, rk4))
      t.push_back(std::move(e));
    AppendStabilityKeys(&t);  // the laws' variants, monitors, adapting human (stability_settings.h)
    return t;
  }();
  return table;
}

}  // namespace

systems::IntegratorSettings PaperLoopConfig::DefaultIntegratorSettings() {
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

double PaperLoopConfig::EffectiveDuration() const {
  if (duration > 0) return duration;
  switch (scenario) {
    case Scenario::kPointToPoint:
      return 15.0;
    case Scenario::kPeriodic:
      return 20.0;
    case Scenario::kArbitrary:
      return 2.0 * std::numbers::pi / omega;
  }
  return 15.0;
}

IntentionSpec PaperLoopConfig::Intention() const {
  IntentionSpec spec;
  if (!intention_csv.empty()) {
    spec.kind = IntentionSpec::Kind::kCsv;
    spec.csv_path = intention_csv;
  } else if (scenario == Scenario::kPointToPoint) {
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

double PaperLoopConfig::EffectiveLearningPeriod() const {
  return learning_period > 0 ? learning_period : 2.0 * std::numbers::pi / omega;
}

void PaperLoopConfig::Validate() const {
  config_keys::CheckRanges(Table(), *this);
  stability.Validate();
  Require(arm.parameters.lc1 > 0 && arm.parameters.lc1 <= arm.parameters.l1, "arm.lc1",
          arm.parameters.lc1, "(0, arm.l1 = " + Format(arm.parameters.l1) + "] m");
  Require(arm.parameters.lc2 > 0 && arm.parameters.lc2 <= arm.parameters.l2, "arm.lc2",
          arm.parameters.lc2, "(0, arm.l2 = " + Format(arm.parameters.l2) + "] m");
  ValidateStartPose();
  if (controller == Controller::kLearning && !estimator_factory) {
    const double T = EffectiveLearningPeriod();
    // Where T comes from, for a message that names every key behind the value.
    const std::string source = learning_period > 0
                                   ? std::string()
                                   : "; learning.period = 0, so T = 2 pi/intention.omega with "
                                     "intention.omega = " +
                                         Format(omega) + " rad/s";
    // The learning memory holds one period of samples: bounded like every other allocation.
    const double periods = T / controller_period;
    Require(periods <= kMaxLearningSamples, "learning.period", T,
            "at most " + Format(kMaxLearningSamples) + " samples of learning memory, i.e. <= " +
                Format(kMaxLearningSamples * controller_period) +
                " s at controller.period = " + Format(controller_period) + " s" + source);
    Require(
        std::abs(periods - std::round(periods)) < 1e-9 * periods && periods >= 1, "learning.period",
        T,
        "a whole number of controller periods (controller.period = " + Format(controller_period) +
            " s)" + source +
            (learning_period > 0 || periods < 1
                 ? std::string()
                 : "; set learning.period = " + Format(std::round(periods) * controller_period) +
                       " explicitly"));
    if (learning_period > 0 && scenario != Scenario::kPointToPoint && intention_csv.empty()) {
      // Law (20) learns x_h one period back: T must be a period of the intention.
      const double intention_period = 2.0 * std::numbers::pi / omega;
      // T is a whole number of ticks, 2 pi/omega need not be: half a tick of mismatch is exact.
      const double k = std::max(1.0, std::round(learning_period / intention_period));
      Require(std::abs(learning_period - k * intention_period) <= 0.5 * controller_period,
              "learning.period", learning_period,
              "0 (follow intention.omega) or a whole multiple of the intention's period 2 "
              "pi/intention.omega = " +
                  Format(intention_period) + " s (intention.omega = " + Format(omega) +
                  " rad/s), within half a controller period");
    }
  }
  try {
    arm.parameters.Validate();
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("arm: ") + e.what());
  }
  try {
    settings.Validate();
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("integrator: ") + e.what());
  }
}

void PaperLoopConfig::ValidateStartPose() const {
  const double q1 = arm.initial_q[0], q2 = arm.initial_q[1];
  // Both IKs divide by sin q2 (J is singular when the arm is stretched or folded).
  const double margin = kStartPoseSingularityMargin;
  const std::string q2_text = "arm.q2 = " + Format(q2) + " rad";
  if (ik_kind == InverseKinematicsKind::kIntegrated) {
    if (!(std::abs(std::sin(q2)) >= std::sin(margin)))
      throw std::invalid_argument(
          q2_text + " is out of range; allowed: |sin arm.q2| >= " + Format(std::sin(margin)) +
          " (the start pose is singular: the arm is stretched or folded)");
    return;
  }
  if (!(q2 >= margin && q2 <= std::numbers::pi - margin))
    throw std::invalid_argument(
        q2_text + " is out of range; allowed: [" + Format(margin) + ", pi - " + Format(margin) +
        "] rad: the closed-form inverse kinematics (ik.kind = closed-form) takes the elbow-up "
        "branch 0 < q2 < pi, and the start pose must be away from the singular stretched (q2 = "
        "0) and folded (q2 = pi) poses");
  // The controller starts from the IK of the start tip position: it must give back this pose.
  const double l1 = arm.parameters.l1, l2 = arm.parameters.l2;
  const double x = l1 * std::cos(q1) + l2 * std::cos(q1 + q2);
  const double y = l1 * std::sin(q1) + l2 * std::sin(q1 + q2);
  const double q1_ik = std::atan2(y, x) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
  if (!(std::abs(q1_ik - q1) <= 1e-9 * (1.0 + std::abs(q1))))
    throw std::invalid_argument(
        "arm.q1 = " + Format(q1) +
        " rad is out of range: the closed-form inverse kinematics gives q1 = " + Format(q1_ik) +
        " rad for the same tip position (an angle 2 pi away); allowed: the pose the IK returns, "
        "here arm.q1 = " +
        Format(q1_ik));
}

std::string PaperLoopConfig::SetValue(std::string_view key, std::string_view value) {
  return config_keys::SetValue(Table(), *this, key, value);
}

bool PaperLoopConfig::KeyInEffect(std::string_view key) const {
  const Entry* e = config_keys::Find(Table(), key);
  return e != nullptr && e->InEffect(*this, controller);
}

std::vector<PaperLoopConfig::KeyInfo> PaperLoopConfig::Keys() const {
  return config_keys::Keys(Table(), *this);
}

}  // namespace forcesync::diagrams
