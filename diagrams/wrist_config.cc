#include "diagrams/wrist_config.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "diagrams/loop_keys.h"

namespace forcesync::diagrams {
namespace {

using config::AnyFinite;
using config::Closed;
using config::FormatNumber;
using config::NonNegative;
using config::OpenClosed;
using config::Positive;
using config::Require;
using C = RigConfig;

config::KeyTable<RigConfig> BuildKeys() {
  using config::NumberKey;
  const InteractionUnits u = InteractionUnits::Joint();
  config::KeyTable<RigConfig> t;
  loop_keys::AddRunKeys(
      &t, "simulated time [s]; 0 = the scenario's (12 s, 6 intention.period, intention.period)");
  t.Add(NumberKey<C>("joint.J", "joint inertia without the rotor [kg m^2]", [](C& c) -> double& {
          return AsWrist(c).joint_inertia;
        }).Allowed(Positive("kg m^2")));
  t.Add(NumberKey<C>("joint.b", "joint viscous friction [N m s/rad]", [](C& c) -> double& {
          return AsWrist(c).joint_friction;
        }).Allowed(NonNegative("N m s/rad")));
  auto motor = [&](const char* key, const char* help, config::Interval allowed,
                   double plants::GearedMotorParameters::*field) {
    t.Add(NumberKey<C>(key, help, [field](C& c) -> double& {
            return AsWrist(c).motor.*field;
          }).Allowed(std::move(allowed)));
  };
  motor("motor.k_t", "motor torque constant [N m/A]", Positive("N m/A"),
        &plants::GearedMotorParameters::torque_constant);
  motor("motor.R", "motor terminal resistance [ohm]", Positive("ohm"),
        &plants::GearedMotorParameters::resistance);
  motor("motor.L", "motor terminal inductance [H]", Positive("H"),
        &plants::GearedMotorParameters::inductance);
  motor("motor.N", "gear ratio (motor turns per joint turn)", Positive(),
        &plants::GearedMotorParameters::gear_ratio);
  motor("motor.efficiency", "transmission efficiency", OpenClosed(0, 1),
        &plants::GearedMotorParameters::efficiency);
  motor("motor.J_rotor", "rotor inertia [kg m^2]", NonNegative("kg m^2"),
        &plants::GearedMotorParameters::rotor_inertia);
  t.Add(config::ChoiceKey<C>(
      "drive.mode", "EPOS2 operating mode",
      [](C& c) -> hardware::epos2::Epos2Mode& { return AsWrist(c).drive_mode; },
      {{"position", hardware::epos2::Epos2Mode::kPosition},
       {"velocity", hardware::epos2::Epos2Mode::kVelocity},
       {"current", hardware::epos2::Epos2Mode::kCurrent}}));
  t.Add(NumberKey<C>("drive.current_period", "current regulator period [s] (10 kHz)",
                     [](C& c) -> double& { return AsWrist(c).current_regulator.period; })
            .Allowed("[1e-6 s, controller.period]"));
  t.Add(NumberKey<C>("drive.current_kp", "current regulator P gain [V/A]", [](C& c) -> double& {
          return AsWrist(c).current_regulator.kp;
        }).Allowed(NonNegative("V/A")));
  t.Add(NumberKey<C>("drive.current_ki", "current regulator I gain [V/(A s)]", [](C& c) -> double& {
          return AsWrist(c).current_regulator.ki;
        }).Allowed(NonNegative("V/(A s)")));
  t.Add(NumberKey<C>("drive.max_voltage", "power stage output limit [V] (0.9 V_CC)",
                     [](C& c) -> double& { return AsWrist(c).current_regulator.max_voltage; })
            .Allowed(Positive("V")));
  t.Add(NumberKey<C>("drive.period", "position/velocity regulator period [s] (1 kHz)",
                     [](C& c) -> double& { return AsWrist(c).motion_regulator.period; })
            .Allowed(Closed(1e-6, 0.1, "s")));
  t.Add(NumberKey<C>("drive.latency", "drive cycle after the controller tick [s]",
                     [](C& c) -> double& { return AsWrist(c).motion_regulator.offset; })
            .Allowed("[0, drive.period) s"));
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
    t.Add(NumberKey<C>(g.key, g.help, [field](C& c) -> double& {
            return AsWrist(c).motion_regulator.*field;
          }).Allowed(NonNegative(g.unit)));
  }
  t.Add(NumberKey<C>("drive.current_limit", "current demand limit [A]", [](C& c) -> double& {
          return AsWrist(c).motion_regulator.current_limit;
        }).Allowed(Positive("A")));
  t.Add(config::WholeKey<C>(
            "timing.angle_delay",
            "ticks the angle and velocity the controller gets are old (1: sampled at the previous "
            "SYNC, as the EPOS2's TPDO gives them)",
            [](C& c) -> int& { return AsWrist(c).timing.angle_delay; }, 0, 1000)
            .Allowed("0 to 1000 ticks"));
  t.Add(NumberKey<C>("timing.jitter",
                     "per-tick command latency jitter [s]: uniform in drive.latency +- jitter, "
                     "taken at the drive's current cycle (drive.current_period)",
                     [](C& c) -> double& { return AsWrist(c).timing.jitter; })
            .Allowed("[0, controller.period) s"));
  t.Add(config::WholeKey<C>(
            "timing.seed", "seed of the command latency jitter",
            [](C& c) -> std::uint64_t& { return AsWrist(c).timing.seed; }, 0,
            std::numeric_limits<std::int64_t>::max())
            .Allowed("a whole number >= 0")
            .When("timing.jitter > 0", [](const C& c) { return AsWrist(c).timing.jitter > 0; }));
  t.Add(config::TextKey<C>("timing.from",
                           "latency.csv of a forcesync hardware run: each tick's command latency "
                           "from its command_us column (repeated past its end; instead of "
                           "timing.jitter); the drive takes the newest command at its cycle",
                           [](C& c) -> std::string& { return AsWrist(c).timing.from; })
            .Allowed("a file path, or empty"));
  loop_keys::AddHumanKeys(&t, u);
  auto p2p = [](const C& c) {
    return c.loop.scenario == Scenario::kPointToPoint && c.loop.intention_csv.empty();
  };
  auto reciprocating = [](const C& c) { return c.PeriodicIntention(); };
  auto angle = [&](const char* key, const char* help, double WristConfig::*field, bool point) {
    t.Add(NumberKey<C>(key, help, [field](C& c) -> double& { return AsWrist(c).*field; })
              .Allowed(AnyFinite("rad"))
              .When(point ? "point-to-point" : "periodic, arbitrary",
                    point ? std::function<bool(const C&)>(p2p)
                          : std::function<bool(const C&)>(reciprocating)));
  };
  angle("intention.start", "point-to-point start angle [rad]", &WristConfig::start_angle, true);
  angle("intention.target", "point-to-point target angle [rad]", &WristConfig::target_angle, true);
  t.Add(NumberKey<C>("intention.move_start", "point-to-point move starts [s]",
                     [](C& c) -> double& { return AsWrist(c).move_start; })
            .Allowed(NonNegative("s"))
            .When("point-to-point", p2p));
  t.Add(NumberKey<C>("intention.move_duration", "point-to-point move duration [s]",
                     [](C& c) -> double& { return AsWrist(c).move_duration; })
            .Allowed(Positive("s"))
            .When("point-to-point", p2p));
  angle("intention.angle1", "periodic/arbitrary first angle (start) [rad]", &WristConfig::angle1,
        false);
  angle("intention.angle2", "periodic/arbitrary second angle [rad]", &WristConfig::angle2, false);
  t.Add(NumberKey<C>("intention.period",
                     "periodic/arbitrary period T [s] (sets the run's length and the learning "
                     "period when they are 0)",
                     [](C& c) -> double& { return AsWrist(c).period; })
            .Allowed(Positive("s"))
            .When("periodic, arbitrary", reciprocating));
  t.Add(NumberKey<C>("intention.stroke", "periodic/arbitrary stroke duration [s]",
                     [](C& c) -> double& { return AsWrist(c).stroke_duration; })
            .Allowed("(0, intention.period / 2] s")
            .When("periodic, arbitrary", reciprocating));
  loop_keys::AddIntentionCsvKey(&t, u);
  loop_keys::AddSensorKeys(&t, u, "torque");
  loop_keys::AddImpedanceKeys(&t, u);
  loop_keys::AddLawKeys(&t, u);
  loop_keys::AddShaperKey(&t);
  auto mode = [](hardware::epos2::Epos2Mode m) {
    return [m](const C& c) { return AsWrist(c).drive_mode == m; };
  };
  t.Add(NumberKey<C>("velocity_mode.position_gain",
                     "velocity setpoint's position correction k_theta [1/s]",
                     [](C& c) -> double& { return AsWrist(c).velocity_position_gain; })
            .Allowed(NonNegative("1/s"))
            .When("drive.mode = velocity", mode(hardware::epos2::Epos2Mode::kVelocity)));
  const auto current = mode(hardware::epos2::Epos2Mode::kCurrent);
  const struct {
    const char* key;
    const char* help;
    double control::JointComputedTorqueSettings::*field;
    config::Interval allowed;
  } model[] = {
      {"current_mode.kp", "computed torque P gain [1/s^2]",
       &control::JointComputedTorqueSettings::kp, NonNegative("1/s^2")},
      {"current_mode.kd", "computed torque D gain [1/s]", &control::JointComputedTorqueSettings::kd,
       NonNegative("1/s")},
      {"current_mode.J", "controller's model: joint inertia [kg m^2]",
       &control::JointComputedTorqueSettings::inertia, Positive("kg m^2")},
      {"current_mode.b", "controller's model: viscous friction [N m s/rad]",
       &control::JointComputedTorqueSettings::viscous_friction, NonNegative("N m s/rad")},
      {"current_mode.torque_per_ampere", "controller's model: joint torque per ampere [N m/A]",
       &control::JointComputedTorqueSettings::torque_per_ampere, Positive("N m/A")},
  };
  for (const auto& m : model) {
    const auto field = m.field;
    t.Add(NumberKey<C>(m.key, m.help,
                       [field](C& c) -> double& { return AsWrist(c).computed_torque.*field; })
              .Allowed(m.allowed)
              .When("drive.mode = current", current));
  }
  loop_keys::AddIntegratorKeys(&t);
  loop_keys::AddMonitorKeys(&t, u);
  loop_keys::AddMetricsKeys(&t, u);
  return t;
}

}  // namespace

const WristConfig& AsWrist(const RigConfig& config) {
  if (const auto* wrist = dynamic_cast<const WristConfig*>(&config)) return *wrist;
  throw std::invalid_argument("a config of the rig '" + std::string(config.rig_name()) +
                              "' where the wrist's was expected");
}

WristConfig& AsWrist(RigConfig& config) {
  return const_cast<WristConfig&>(AsWrist(static_cast<const RigConfig&>(config)));
}

WristConfig::WristConfig() {
  loop.human = {0.1, 2.0, 0.02, 0.01, 0.0};
  loop.m_d = 0.01;
  loop.c_d = 0.8;
  loop.g_d = 0.0;
  // The experiment's gains, one per law; its network: raw joint-space inputs (1 N m, 1 rad,
  // 1 rad/s, centres 0), p = 10 Gaussians at 0 with η = 1, a constant basis, ε = 1e-4 rad.
  control::LawParameters& p = loop.laws;
  p.SetNumber("adaptive.gamma", 0.06);
  p.SetNumber("learning.gamma", 0.36);
  p.SetNumber("nn.gamma", 0.01);
  p.SetNumber("nn.grid", 0);
  p.SetNumber("nn.bases", 10);
  p.SetNumber("nn.width", 1.0);
  p.SetNumber("nn.f_scale", 1.0);
  p.SetNumber("nn.x_center", 0.0);
  p.SetNumber("nn.x_scale", 1.0);
  p.SetNumber("nn.xdot_scale", 1.0);
  p.SetNumber("nn.epsilon", 1e-4);
  p.SetNumber("nn.constant_basis", 1.0);
  // rk4: the 10 kHz current regulator restarts an error-controlled integrator every 0.1 ms, so
  // CVODE's step control buys nothing (docs/wrist_experiment.md: rk4 at 50 µs matches CVODE Adams
  // at rtol 1e-8 to 5e-9 N m, at a twentieth of the time).
  loop.integrator = systems::IntegratorKind::kRk4;
  loop.settings = DefaultIntegratorSettings();
  loop.metrics_threshold = 0.01;
  loop.monitors.converged_rms = 0.01;
}

plants::Epos2CurrentRegulatorSettings WristConfig::DefaultCurrentRegulator() {
  return plants::Epos2CurrentRegulatorSettings::Tuned(
      plants::GearedMotorParameters{}, plants::Epos2CurrentRegulatorSettings::kDefaultBandwidth,
      plants::Epos2CurrentRegulatorSettings::kDefaultSupplyVoltage);
}

plants::Epos2MotionRegulatorSettings WristConfig::DefaultMotionRegulator() {
  const plants::GearedMotorParameters motor;
  return plants::Epos2MotionRegulatorSettings::Tuned(
      kDefaultJointInertia + motor.ReflectedInertia(), kDefaultJointFriction,
      motor.JointTorquePerAmpere(), kDefaultPositionBandwidth, kDefaultVelocityBandwidth,
      kDefaultCurrentLimit);
}

control::JointComputedTorqueSettings WristConfig::DefaultComputedTorque() {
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

systems::IntegratorSettings WristConfig::DefaultIntegratorSettings() {
  // The current regulator holds the motor voltage for 0.1 ms: CVODE restarts at every one of its
  // ticks, so its first step is that tick.
  systems::IntegratorSettings s;
  s.rtol = 1e-4;
  s.atol = 1e-7;
  s.initial_step = 1e-4;
  s.fixed_step = 5e-5;
  return s;
}

const config::KeyTable<RigConfig>& WristConfig::Keys() const {
  static KeyTableCache cache(&BuildKeys);
  return cache.Get();
}

double WristConfig::EffectiveDuration() const {
  if (loop.duration > 0) return loop.duration;
  switch (loop.scenario) {
    case Scenario::kPointToPoint:
      return 12.0;
    case Scenario::kPeriodic:
      return 6.0 * period;
    case Scenario::kArbitrary:
      return period;
  }
  return 12.0;
}

std::string WristConfig::DurationSource() const {
  if (loop.duration > 0 || loop.scenario == Scenario::kPointToPoint)
    return RigConfig::DurationSource();
  return std::string("run.duration = 0: the ") +
         (loop.scenario == Scenario::kPeriodic ? "periodic scenario's 6 intention.period"
                                               : "arbitrary scenario's one intention.period") +
         ", intention.period = " + FormatNumber(period) + " s";
}

std::string WristConfig::DurationKey() const {
  return loop.duration > 0 || loop.scenario == Scenario::kPointToPoint ? "run.duration"
                                                                       : "intention.period";
}

std::string WristConfig::IntentionPeriodSource() const {
  return "intention.period = " + FormatNumber(period) + " s";
}

std::vector<std::pair<std::string, double>> WristConfig::Clocks() const {
  return {{"controller.period", loop.controller_period},
          {"drive.current_period", current_regulator.period},
          {"drive.period", motion_regulator.period}};
}

double WristConfig::StartPosition() const {
  return loop.scenario == Scenario::kPointToPoint ? start_angle : angle1;
}

IntentionSpec WristConfig::Intention() const {
  IntentionSpec spec;
  if (!loop.intention_csv.empty()) {
    spec.kind = IntentionSpec::Kind::kCsv;
    spec.csv_path = loop.intention_csv;
  } else if (loop.scenario == Scenario::kPointToPoint) {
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

std::string WristConfig::VaryingTickMap() const {
  if (!timing.VaryingLatency()) return "";
  return (timing.from.empty() ? "timing.jitter = " + FormatNumber(timing.jitter) + " s"
                              : "timing.from = " + timing.from) +
         " varies the command's latency tick by tick: linearisation needs one tick map "
         "(timing.jitter = 0 and timing.from empty; a fixed latency is drive.latency)";
}

void WristConfig::ValidateRig() const {
  if (drive_mode == hardware::epos2::Epos2Mode::kProfilePosition)
    throw std::invalid_argument(
        "drive.mode = profile-position is out of range; allowed: position | velocity | current "
        "(the controller commands a setpoint every tick)");
  auto finite = [](double v) { return std::isfinite(v); };
  const plants::Epos2CurrentRegulatorSettings& cr = current_regulator;
  // 1e-6 s bounds the current regulator's ticks per simulated second, like controller.period's.
  Require(finite(cr.period) && cr.period >= 1e-6 && cr.period <= loop.controller_period,
          "drive.current_period", cr.period,
          "[1e-6, controller.period = " + FormatNumber(loop.controller_period) + "] s");
  const plants::Epos2MotionRegulatorSettings& mr = motion_regulator;
  Require(finite(mr.offset) && mr.offset >= 0 && mr.offset < mr.period, "drive.latency", mr.offset,
          "[0, drive.period) s");
  Require(finite(timing.jitter) && timing.jitter >= 0 && timing.jitter < loop.controller_period,
          "timing.jitter", timing.jitter,
          "[0, controller.period = " + FormatNumber(loop.controller_period) + ") s");
  if (timing.VaryingLatency()) {
    const double ratio = loop.controller_period / cr.period;
    Require(std::abs(ratio - std::round(ratio)) <= 1e-9 * ratio, "drive.current_period", cr.period,
            "a whole fraction of controller.period = " + FormatNumber(loop.controller_period) +
                " s when the command latency varies (timing.jitter, timing.from)");
  }
  Require(finite(stroke_duration) && stroke_duration > 0 && stroke_duration <= period / 2,
          "intention.stroke", stroke_duration,
          "(0, intention.period / 2 = " + FormatNumber(period / 2) + "] s");
}

}  // namespace forcesync::diagrams
