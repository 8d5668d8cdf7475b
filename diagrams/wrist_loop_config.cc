#include "diagrams/wrist_loop_config.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "diagrams/config_keys.h"

namespace forcesync::diagrams {
namespace {

using config_keys::Format;
using config_keys::ParseBool;
using config_keys::ParseCount;
using config_keys::Require;
using Entry = config_keys::Entry<WristLoopConfig>;
using config_keys::Number;

template <class Get>
Entry NumberAt(const char* key, const char* help, Get get) {
  return config_keys::NumberAt<WristLoopConfig>(key, help, get);
}

const std::vector<Entry>& Table() {
  using C = WristLoopConfig;
  using config_keys::AnyFinite;
  using config_keys::Bit;
  using config_keys::Closed;
  using config_keys::NonNegative;
  using config_keys::OpenClosed;
  using config_keys::Positive;
  static const std::vector<Entry> table = [] {
    auto p2p = [](const C& c) {
      return c.scenario == Scenario::kPointToPoint && c.intention_csv.empty();
    };
    auto reciprocating = [](const C& c) {
      return c.scenario != Scenario::kPointToPoint && c.intention_csv.empty();
    };
    auto mode = [](plants::Epos2OperatingMode m) {
      return [m](const C& c) { return c.drive_mode == m; };
    };
    auto rk4 = [](const C& c) { return c.integrator == systems::IntegratorKind::kRk4; };
    auto error_controlled = [](const C& c) {
      return c.integrator != systems::IntegratorKind::kRk4;
    };
    std::vector<Entry> t;
    t.push_back(Entry{
        "run.scenario", "the case of the experiment (the intention theta_h(t))",
        [](const C& c) { return std::string(ToString(c.scenario)); },
        [](C& c, std::string_view, std::string_view v) {
          c.scenario = ParseScenario(v);
        }}.Allowed("point-to-point | periodic | arbitrary"));
    t.push_back(Entry{
        "run.controller", "the controller: damping control or a law of the rest position",
        [](const C& c) { return std::string(ToString(c.controller)); },
        [](C& c, std::string_view, std::string_view v) {
          c.controller = ParseController(v);
        }}.Allowed("impedance | adaptive | learning | nn"));
    config_keys::Interval duration = Closed(1e-6, 1e6, "s");
    duration.allow_zero = true;
    t.push_back(Number("run.duration",
                       "simulated time [s]; 0 = the scenario's (12 s, 6 intention.period, "
                       "intention.period)",
                       &C::duration)
                    .Allowed(duration));
    t.push_back(
        Number("controller.period", "controller sample period dt [s]", &C::controller_period)
            .Allowed(Closed(1e-6, 0.1, "s")));
    t.push_back(Number("log.period", "trajectory row period [s] (rows are bounded: --max-rows)",
                       &C::log_period)
                    .Allowed(Positive("s")));
    t.push_back(config_keys::PlotsRendererEntry<C>());
    t.push_back(Number("joint.J", "joint inertia without the rotor [kg m^2]", &C::joint_inertia)
                    .Allowed(Positive("kg m^2")));
    t.push_back(Number("joint.b", "joint viscous friction [N m s/rad]", &C::joint_friction)
                    .Allowed(NonNegative("N m s/rad")));
    t.push_back(NumberAt("motor.k_t", "motor torque constant [N m/A]", [](C& c) -> double& {
                  return c.motor.torque_constant;
                }).Allowed(Positive("N m/A")));
    t.push_back(NumberAt("motor.R", "motor terminal resistance [ohm]", [](C& c) -> double& {
                  return c.motor.resistance;
                }).Allowed(Positive("ohm")));
    t.push_back(NumberAt("motor.L", "motor terminal inductance [H]", [](C& c) -> double& {
                  return c.motor.inductance;
                }).Allowed(Positive("H")));
    t.push_back(NumberAt("motor.N", "gear ratio (motor turns per joint turn)", [](C& c) -> double& {
                  return c.motor.gear_ratio;
                }).Allowed(Positive()));
    t.push_back(NumberAt("motor.efficiency", "transmission efficiency", [](C& c) -> double& {
                  return c.motor.efficiency;
                }).Allowed(OpenClosed(0, 1)));
    t.push_back(NumberAt("motor.J_rotor", "rotor inertia [kg m^2]", [](C& c) -> double& {
                  return c.motor.rotor_inertia;
                }).Allowed(NonNegative("kg m^2")));
    t.push_back(Entry{
        "drive.mode", "EPOS2 operating mode",
        [](const C& c) { return std::string(plants::ToString(c.drive_mode)); },
        [](C& c, std::string_view, std::string_view v) {
          c.drive_mode = plants::ParseEpos2OperatingMode(v);
        }}.Allowed("position | velocity | current"));
    t.push_back(NumberAt("drive.current_period", "current regulator period [s] (10 kHz)",
                         [](C& c) -> double& { return c.current_regulator.period; })
                    .Allowed("[1e-6 s, controller.period]"));
    t.push_back(NumberAt("drive.current_kp", "current regulator P gain [V/A]", [](C& c) -> double& {
                  return c.current_regulator.kp;
                }).Allowed(NonNegative("V/A")));
    t.push_back(
        NumberAt("drive.current_ki", "current regulator I gain [V/(A s)]", [](C& c) -> double& {
          return c.current_regulator.ki;
        }).Allowed(NonNegative("V/(A s)")));
    t.push_back(NumberAt("drive.max_voltage", "power stage output limit [V] (0.9 V_CC)",
                         [](C& c) -> double& { return c.current_regulator.max_voltage; })
                    .Allowed(Positive("V")));
    t.push_back(NumberAt("drive.period", "position/velocity regulator period [s] (1 kHz)",
                         [](C& c) -> double& { return c.motion_regulator.period; })
                    .Allowed(Closed(1e-6, 0.1, "s")));
    t.push_back(
        NumberAt("drive.latency", "drive cycle after the controller tick [s]", [](C& c) -> double& {
          return c.motion_regulator.offset;
        }).Allowed("[0, drive.period) s"));
    const struct {
      const char* key;
      const char* help;
      double plants::Epos2MotionRegulatorSettings::*field;
      const char* unit;
    } gains[] = {
        {"drive.position_kp", "position regulator P gain [A/rad]",
         &plants::Epos2MotionRegulatorSettings::position_kp, "A/rad"},
        {"drive.position_ki", "position regulator I gain [A/(rad s)]",
         &plants::Epos2MotionRegulatorSettings::position_ki, "A/(rad s)"},
        {"drive.position_kd", "position regulator D gain [A s/rad]",
         &plants::Epos2MotionRegulatorSettings::position_kd, "A s/rad"},
        {"drive.velocity_kp", "velocity regulator P gain [A s/rad]",
         &plants::Epos2MotionRegulatorSettings::velocity_kp, "A s/rad"},
        {"drive.velocity_ki", "velocity regulator I gain [A/rad]",
         &plants::Epos2MotionRegulatorSettings::velocity_ki, "A/rad"},
        {"drive.velocity_feedforward", "velocity feed-forward [A s/rad]",
         &plants::Epos2MotionRegulatorSettings::velocity_feedforward, "A s/rad"},
        {"drive.acceleration_feedforward", "acceleration feed-forward [A s^2/rad]",
         &plants::Epos2MotionRegulatorSettings::acceleration_feedforward, "A s^2/rad"},
    };
    for (const auto& g : gains) {
      const auto field = g.field;
      t.push_back(NumberAt(g.key, g.help, [field](C& c) -> double& {
                    return c.motion_regulator.*field;
                  }).Allowed(NonNegative(g.unit)));
    }
    t.push_back(NumberAt("drive.current_limit", "current demand limit [A]", [](C& c) -> double& {
                  return c.motion_regulator.current_limit;
                }).Allowed(Positive("A")));
    t.push_back(Number("human.c_h", "limb damping c_h [N m s/rad]", &C::c_h)
                    .Allowed(NonNegative("N m s/rad")));
    t.push_back(
        Number("human.k_h", "limb stiffness k_h [N m/rad]", &C::k_h).Allowed(Positive("N m/rad")));
    t.push_back(Number("human.k1", "uncertainty coefficient k1 [N m/rad]", &C::k1)
                    .Allowed(NonNegative("N m/rad")));
    t.push_back(Number("human.k2", "uncertainty coefficient k2 [N m s/rad]", &C::k2)
                    .Allowed(NonNegative("N m s/rad")));
    t.push_back(Number("intention.start", "point-to-point start angle [rad]", &C::start_angle)
                    .Allowed(AnyFinite("rad"))
                    .When("point-to-point", p2p));
    t.push_back(Number("intention.target", "point-to-point target angle [rad]", &C::target_angle)
                    .Allowed(AnyFinite("rad"))
                    .When("point-to-point", p2p));
    t.push_back(Number("intention.move_start", "point-to-point move starts [s]", &C::move_start)
                    .Allowed(NonNegative("s"))
                    .When("point-to-point", p2p));
    t.push_back(
        Number("intention.move_duration", "point-to-point move duration [s]", &C::move_duration)
            .Allowed(Positive("s"))
            .When("point-to-point", p2p));
    t.push_back(
        Number("intention.angle1", "periodic/arbitrary first angle (start) [rad]", &C::angle1)
            .Allowed(AnyFinite("rad"))
            .When("periodic, arbitrary", reciprocating));
    t.push_back(Number("intention.angle2", "periodic/arbitrary second angle [rad]", &C::angle2)
                    .Allowed(AnyFinite("rad"))
                    .When("periodic, arbitrary", reciprocating));
    t.push_back(Number("intention.period",
                       "periodic/arbitrary period T [s] (sets the run's length and the learning "
                       "period when they are 0)",
                       &C::period)
                    .Allowed(Positive("s"))
                    .When("periodic, arbitrary", reciprocating));
    t.push_back(
        Number("intention.stroke", "periodic/arbitrary stroke duration [s]", &C::stroke_duration)
            .Allowed("(0, intention.period / 2] s")
            .When("periodic, arbitrary", reciprocating));
    t.push_back(Entry{
        "intention.csv", "recorded intention, CSV 't,x_h' in rad (replaces the curve)",
        [](const C& c) { return c.intention_csv; },
        [](C& c, std::string_view, std::string_view v) {
          c.intention_csv = std::string(v);
        }}.Allowed("a file path, or empty"));
    for (Entry& e : config_keys::SensorEntries<C>(
             {"torque sensor bias [N m]", "torque sensor noise standard deviation [N m]",
              "torque sensor noise seed", "torque sensor delay [controller ticks]", "N m"}))
      t.push_back(std::move(e));
    t.push_back(Number("impedance.m_d", "impedance inertia M_d [N m s^2/rad]", &C::m_d)
                    .Allowed(Positive("N m s^2/rad")));
    t.push_back(Number("impedance.c_d", "impedance damping C_d [N m s/rad]", &C::c_d)
                    .Allowed(Positive("N m s/rad")));
    t.push_back(Number("impedance.g_d", "impedance stiffness G_d [N m/rad]", &C::g_d)
                    .Allowed(NonNegative("N m/rad")));
    t.push_back(Number("adaptive.gamma", "gamma of the adaptive law (18)", &C::adaptive_gamma)
                    .Allowed(Positive())
                    .For(Bit(Controller::kAdaptive)));
    t.push_back(Number("learning.gamma", "gamma of the learning law (20)", &C::learning_gamma)
                    .Allowed(Positive())
                    .For(Bit(Controller::kLearning)));
    t.push_back(Number("learning.period",
                       "learning period T [s]; 0 = intention.period; a whole number of "
                       "controller.period",
                       &C::learning_period)
                    .Allowed(NonNegative("s"))
                    .For(Bit(Controller::kLearning)));
    t.push_back(Entry{
        "learning.seed", "first-period seed of the learning memory",
        [](const C& c) { return std::string(config_keys::LearningSeedName(c.learning_seed)); },
        [](C& c, std::string_view k, std::string_view v) {
          c.learning_seed = config_keys::ParseLearningSeed(k, v);
        }}.Allowed("impedance | constant | zero")
                    .For(Bit(Controller::kLearning)));
    const config_keys::ControllerSet nn = Bit(Controller::kNn);
    t.push_back(Number("nn.gamma", "gamma of the network law (21)", &C::nn_gamma)
                    .Allowed(Positive())
                    .For(nn));
    Entry bases{
        "nn.bases", "number p of Gaussians (centres at 0)",
        [](const C& c) { return std::to_string(c.nn_bases); },
        [](C& c, std::string_view k, std::string_view v) { c.nn_bases = ParseCount<int>(k, v); }};
    bases.number = [](const C& c) { return static_cast<double>(c.nn_bases); };
    config_keys::Interval bases_range = Closed(1, control::RbfEstimator::kMaxBases);
    bases_range.text = "1 to " + std::to_string(control::RbfEstimator::kMaxBases);
    t.push_back(std::move(bases).Allowed(bases_range).For(nn));
    t.push_back(Number("nn.width", "Gaussian width eta (scaled input units)", &C::nn_width)
                    .Allowed(Positive())
                    .For(nn));
    t.push_back(NumberAt("nn.f_scale", "network input scale of tau [N m]",
                         [](C& c) -> double& { return c.network.scaling.f_scale; })
                    .Allowed(Positive("N m"))
                    .For(nn));
    t.push_back(NumberAt("nn.x_center", "network input centre of theta [rad]",
                         [](C& c) -> double& { return c.network.scaling.x_center; })
                    .Allowed(AnyFinite("rad"))
                    .For(nn));
    t.push_back(NumberAt("nn.x_scale", "network input scale of theta [rad]",
                         [](C& c) -> double& { return c.network.scaling.x_scale; })
                    .Allowed(Positive("rad"))
                    .For(nn));
    t.push_back(NumberAt("nn.xdot_scale", "network input scale of thetadot [rad/s]",
                         [](C& c) -> double& { return c.network.scaling.xdot_scale; })
                    .Allowed(Positive("rad/s"))
                    .For(nn));
    t.push_back(NumberAt("nn.epsilon", "robust term epsilon of (21) [rad]",
                         [](C& c) -> double& { return c.network.epsilon; })
                    .Allowed(NonNegative("rad"))
                    .For(nn));
    t.push_back(Entry{
        "nn.constant_basis", "add the constant basis s_0 = 1",
        [](const C& c) { return std::string(c.network.constant_basis ? "true" : "false"); },
        [](C& c, std::string_view k, std::string_view v) {
          c.network.constant_basis = ParseBool(k, v);
        }}.Allowed("true | false")
                    .For(nn));
    t.push_back(
        Number("shaper.omega", "reference shaper natural frequency [rad/s]", &C::shaper_omega)
            .Allowed(Positive("rad/s")));
    t.push_back(Number("velocity_mode.position_gain",
                       "velocity setpoint's position correction k_theta [1/s]",
                       &C::velocity_position_gain)
                    .Allowed(NonNegative("1/s"))
                    .When("drive.mode = velocity", mode(plants::Epos2OperatingMode::kVelocity)));
    const auto current = mode(plants::Epos2OperatingMode::kCurrent);
    t.push_back(NumberAt("current_mode.kp", "computed torque P gain [1/s^2]",
                         [](C& c) -> double& { return c.computed_torque.kp; })
                    .Allowed(NonNegative("1/s^2"))
                    .When("drive.mode = current", current));
    t.push_back(NumberAt("current_mode.kd", "computed torque D gain [1/s]",
                         [](C& c) -> double& { return c.computed_torque.kd; })
                    .Allowed(NonNegative("1/s"))
                    .When("drive.mode = current", current));
    t.push_back(NumberAt("current_mode.J", "controller's model: joint inertia [kg m^2]",
                         [](C& c) -> double& { return c.computed_torque.inertia; })
                    .Allowed(Positive("kg m^2"))
                    .When("drive.mode = current", current));
    t.push_back(NumberAt("current_mode.b", "controller's model: viscous friction [N m s/rad]",
                         [](C& c) -> double& { return c.computed_torque.viscous_friction; })
                    .Allowed(NonNegative("N m s/rad"))
                    .When("drive.mode = current", current));
    t.push_back(NumberAt("current_mode.torque_per_ampere",
                         "controller's model: joint torque per ampere [N m/A]",
                         [](C& c) -> double& { return c.computed_torque.torque_per_ampere; })
                    .Allowed(Positive("N m/A"))
                    .When("drive.mode = current", current));
    t.push_back(
        Number("metrics.threshold", "torque threshold of 'time below' [N m]", &C::torque_threshold)
            .Allowed(Positive("N m")));
    t.push_back(Entry{
        "integrator.method", "the integration method",
        [](const C& c) { return std::string(systems::IntegratorKindName(c.integrator)); },
        [](C& c, std::string_view, std::string_view v) {
          c.integrator = systems::ParseIntegratorKind(v);
        }}.Allowed("cvode-adams | cvode-bdf | dopri5 | rk4"));
    for (Entry& e : config_keys::IntegratorEntries<C>(
             &C::settings, "cvode-adams, cvode-bdf, dopri5", error_controlled, rk4))
      t.push_back(std::move(e));
    return t;
  }();
  return table;
}

bool Finite(double v) { return std::isfinite(v); }

}  // namespace

plants::Epos2CurrentRegulatorSettings WristLoopConfig::DefaultCurrentRegulator() {
  return plants::Epos2CurrentRegulatorSettings::Tuned(
      plants::GearedMotorParameters{}, plants::Epos2CurrentRegulatorSettings::kDefaultBandwidth,
      plants::Epos2CurrentRegulatorSettings::kDefaultSupplyVoltage);
}

plants::Epos2MotionRegulatorSettings WristLoopConfig::DefaultMotionRegulator() {
  const plants::GearedMotorParameters motor;
  return plants::Epos2MotionRegulatorSettings::Tuned(
      kDefaultJointInertia + motor.ReflectedInertia(), kDefaultJointFriction,
      motor.JointTorquePerAmpere(), kDefaultPositionBandwidth, kDefaultVelocityBandwidth,
      kDefaultCurrentLimit);
}

control::JointComputedTorqueSettings WristLoopConfig::DefaultComputedTorque() {
  const plants::GearedMotorParameters motor;
  control::JointComputedTorqueSettings s;
  s.inertia = kDefaultJointInertia + motor.ReflectedInertia();
  s.viscous_friction = kDefaultJointFriction;
  s.torque_per_ampere = motor.JointTorquePerAmpere();
  const double omega = 30.0;
  s.kp = omega * omega;
  s.kd = 2.0 * omega;
  return s;
}

control::RbfNetwork WristLoopConfig::PaperNetwork() {
  control::RbfNetwork n;
  n.scaling = control::RbfInputScaling{};  // raw: 1 N m, 1 rad, 1 rad/s, centres 0
  n.epsilon = 1e-4;
  n.constant_basis = true;
  return n;
}

systems::IntegratorSettings WristLoopConfig::DefaultIntegratorSettings() {
  // The current regulator holds the motor voltage for 0.1 ms: CVODE restarts at every one of its
  // ticks, so its first step is that tick.
  systems::IntegratorSettings s;
  s.rtol = 1e-4;
  s.atol = 1e-7;
  s.initial_step = 1e-4;
  s.fixed_step = 5e-5;
  return s;
}

double WristLoopConfig::EffectiveDuration() const {
  if (duration > 0) return duration;
  switch (scenario) {
    case Scenario::kPointToPoint:
      return 12.0;
    case Scenario::kPeriodic:
      return 6.0 * period;
    case Scenario::kArbitrary:
      return period;
  }
  return 12.0;
}

double WristLoopConfig::EffectiveLearningPeriod() const {
  return learning_period > 0 ? learning_period : period;
}

double WristLoopConfig::StartAngle() const {
  return scenario == Scenario::kPointToPoint ? start_angle : angle1;
}

IntentionSpec WristLoopConfig::Intention() const {
  IntentionSpec spec;
  if (!intention_csv.empty()) {
    spec.kind = IntentionSpec::Kind::kCsv;
    spec.csv_path = intention_csv;
  } else if (scenario == Scenario::kPointToPoint) {
    spec.kind = IntentionSpec::Kind::kMinimumJerk;
    spec.start = start_angle;
    spec.target = target_angle;
    spec.t0 = move_start;
    spec.t1 = move_start + move_duration;
  } else {
    spec.kind = IntentionSpec::Kind::kReciprocatingMinimumJerk;
    spec.start = angle1;
    spec.target = angle2;
    spec.period = period;
    spec.stroke = stroke_duration;
  }
  return spec;
}

control::RbfNetwork WristLoopConfig::EffectiveNetwork() const {
  control::RbfNetwork n = network;
  bool grid = false;
  for (const auto& levels : n.grid_levels) grid = grid || !levels.empty();
  if (!grid && n.centres.empty()) {
    n.centres.assign(static_cast<size_t>(nn_bases), Eigen::Vector3d::Zero());
    n.widths = {nn_width};
  }
  return n;
}

double WristLoopConfig::Gamma() const {
  switch (controller) {
    case Controller::kImpedance:
      return 0.0;
    case Controller::kAdaptive:
      return adaptive_gamma;
    case Controller::kLearning:
      return learning_gamma;
    case Controller::kNn:
      return nn_gamma;
  }
  return 0.0;
}

void WristLoopConfig::Validate() const {
  config_keys::CheckRanges(Table(), *this);
  const plants::Epos2CurrentRegulatorSettings& cr = current_regulator;
  // 1e-6 s bounds the current regulator's ticks per simulated second, like controller.period's.
  Require(Finite(cr.period) && cr.period >= 1e-6 && cr.period <= controller_period,
          "drive.current_period", cr.period,
          "[1e-6, controller.period = " + Format(controller_period) + "] s");
  const plants::Epos2MotionRegulatorSettings& mr = motion_regulator;
  Require(Finite(mr.offset) && mr.offset >= 0 && mr.offset < mr.period, "drive.latency", mr.offset,
          "[0, drive.period) s");
  Require(Finite(stroke_duration) && stroke_duration > 0 && stroke_duration <= period / 2,
          "intention.stroke", stroke_duration,
          "(0, intention.period / 2 = " + Format(period / 2) + "] s");
  if (controller == Controller::kLearning && !estimator_factory) {
    const double T = EffectiveLearningPeriod();
    const std::string source =
        learning_period > 0
            ? std::string()
            : "; learning.period = 0, so T = intention.period = " + Format(period) + " s";
    const double periods = T / controller_period;
    Require(periods <= kMaxLearningSamples, "learning.period", T,
            "at most " + Format(kMaxLearningSamples) + " samples of learning memory, i.e. <= " +
                Format(kMaxLearningSamples * controller_period) +
                " s at controller.period = " + Format(controller_period) + " s" + source);
    Require(std::abs(periods - std::round(periods)) < 1e-9 * periods && periods >= 1,
            "learning.period", T,
            "a whole number of controller periods (controller.period = " +
                Format(controller_period) + " s)" + source);
    if (learning_period > 0 && scenario != Scenario::kPointToPoint && intention_csv.empty()) {
      // Law (20) learns θ_h one period back: T must be a period of the intention.
      const double k = std::max(1.0, std::round(learning_period / period));
      Require(std::abs(learning_period - k * period) <= 0.5 * controller_period, "learning.period",
              learning_period,
              "0 (follow intention.period) or a whole multiple of intention.period = " +
                  Format(period) + " s, within half a controller period");
    }
  }
  try {
    settings.Validate();
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("integrator: ") + e.what());
  }
}

std::string WristLoopConfig::SetValue(std::string_view key, std::string_view value) {
  return config_keys::SetValue(Table(), *this, key, value);
}

bool WristLoopConfig::KeyInEffect(std::string_view key) const {
  const Entry* e = config_keys::Find(Table(), key);
  return e != nullptr && e->InEffect(*this, controller);
}

std::vector<WristLoopConfig::KeyInfo> WristLoopConfig::Keys() const {
  return config_keys::Keys(Table(), *this);
}

}  // namespace forcesync::diagrams
