#include "plants/epos2_motion_regulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "plants/epos2_current_regulator.h"
#include "plants/geared_motor.h"
#include "plants/single_joint_plant.h"
#include "systems/framework/context.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/event_executor.h"
#include "systems/simulation/simulator.h"

namespace forcesync::plants {
namespace {

constexpr double kT = 1e-3;

Epos2MotionRegulatorSettings Gains(hardware::epos2::Epos2Mode mode) {
  Epos2MotionRegulatorSettings s;
  s.mode = mode;
  s.period = kT;
  s.position_kp = 100.0;
  s.position_ki = 2000.0;
  s.position_kd = 2.0;
  s.velocity_kp = 3.0;
  s.velocity_ki = 200.0;
  s.velocity_feedforward = 0.02;
  s.acceleration_feedforward = 0.01;
  s.current_limit = 1e4;
  return s;
}

// Ticks the regulator alone: setpoint s_j, angle θ_j, rate θ̇_j per tick; returns i_d per tick.
std::vector<double> Demands(const Epos2MotionRegulator& reg, const std::vector<double>& setpoint,
                            const std::vector<double>& angle, const std::vector<double>& rate) {
  auto context = reg.CreateDefaultContext();
  systems::EventExecutor executor(context.get());
  std::vector<double> out;
  for (size_t j = 0; j < setpoint.size(); ++j) {
    context->FixInputPort(reg.get_setpoint_input(), setpoint[j]);
    context->FixInputPort(reg.get_angle_input(), angle[j]);
    context->FixInputPort(reg.get_angular_velocity_input(), rate[j]);
    EXPECT_TRUE(executor.Tick(static_cast<double>(j) * kT).ok);
    out.push_back(context->GetOutput(reg.get_current_demand_output()));
  }
  return out;
}

TEST(Epos2MotionRegulatorTest, PositionModeIsPidWithFeedForwardOfTheSetpointStream) {
  const Epos2MotionRegulator reg("drive", Gains(hardware::epos2::Epos2Mode::kPosition));
  const std::vector<double> s = {0.10, 0.12, 0.15, 0.15}, th = {0.05, 0.06, 0.08, 0.11};
  const std::vector<double> i_d = Demands(reg, s, th, {0, 0, 0, 0});
  // Written out from the firmware's law, tick by tick (e = s − θ; I sums T e of earlier ticks).
  const double e0 = 0.05, e1 = 0.06, e2 = 0.07, e3 = 0.04;
  EXPECT_NEAR(i_d[0], 100 * e0, 1e-12);  // no history: no D, no feed-forward
  EXPECT_NEAR(i_d[1], 100 * e1 + 2000 * kT * e0 + 2.0 * (e1 - e0) / kT + 0.02 * 0.02 / kT, 1e-9);
  EXPECT_NEAR(i_d[2],
              100 * e2 + 2000 * kT * (e0 + e1) + 2.0 * (e2 - e1) / kT + 0.02 * 0.03 / kT +
                  0.01 * (0.15 - 2 * 0.12 + 0.10) / (kT * kT),
              1e-8);
  EXPECT_NEAR(i_d[3],
              100 * e3 + 2000 * kT * (e0 + e1 + e2) + 2.0 * (e3 - e2) / kT + 0.0 +
                  0.01 * (0.15 - 2 * 0.15 + 0.12) / (kT * kT),
              1e-8);
}

TEST(Epos2MotionRegulatorTest, VelocityModeIsPiWithFeedForward) {
  const Epos2MotionRegulator reg("drive", Gains(hardware::epos2::Epos2Mode::kVelocity));
  const std::vector<double> s = {1.0, 1.5, 1.5}, rate = {0.0, 0.5, 1.4};
  const std::vector<double> i_d = Demands(reg, s, {9, 9, 9}, rate);  // the angle is not read
  EXPECT_NEAR(i_d[0], 3.0 * 1.0 + 0.02 * 1.0, 1e-12);
  EXPECT_NEAR(i_d[1], 3.0 * 1.0 + 200 * kT * 1.0 + 0.02 * 1.5 + 0.01 * 0.5 / kT, 1e-10);
  EXPECT_NEAR(i_d[2], 3.0 * 0.1 + 200 * kT * 2.0 + 0.02 * 1.5, 1e-10);
}

TEST(Epos2MotionRegulatorTest, CurrentModePassesTheSetpointWithinTheLimit) {
  Epos2MotionRegulatorSettings g = Gains(hardware::epos2::Epos2Mode::kCurrent);
  g.current_limit = 4.0;
  const Epos2MotionRegulator reg("drive", g);
  const std::vector<double> i_d = Demands(reg, {1.5, -3.9, 7.0, -9.0}, {1, 2, 3, 4}, {5, 6, 7, 8});
  EXPECT_EQ(i_d, (std::vector<double>{1.5, -3.9, 4.0, -4.0}));
}

TEST(Epos2MotionRegulatorTest, TheLimitStopsTheIntegral) {
  Epos2MotionRegulatorSettings g = Gains(hardware::epos2::Epos2Mode::kPosition);
  g.position_kd = 0.0;
  g.velocity_feedforward = g.acceleration_feedforward = 0.0;
  g.current_limit = 5.0;
  const Epos2MotionRegulator reg("drive", g);
  // e = 1 rad: K_p e = 100 A, clamped; the integral must not grow while clamped, so when the error
  // drops to 0.01 rad the demand is K_p e = 1 A, not 1 A + K_i · (three ticks of 1 rad).
  const std::vector<double> i_d = Demands(reg, {1, 1, 1, 0.01}, {0, 0, 0, 0}, {0, 0, 0, 0});
  EXPECT_EQ(i_d[0], 5.0);
  EXPECT_EQ(i_d[2], 5.0);
  EXPECT_NEAR(i_d[3], 100 * 0.01, 1e-12);
}

TEST(Epos2MotionRegulatorTest, TicksAtItsOffset) {
  Epos2MotionRegulatorSettings g = Gains(hardware::epos2::Epos2Mode::kCurrent);
  g.offset = 4e-4;
  const Epos2MotionRegulator reg("drive", g);
  ASSERT_EQ(reg.periodic_updates().size(), 1u);
  EXPECT_EQ(reg.periodic_updates()[0].offset, 4e-4);
  EXPECT_EQ(reg.periodic_updates()[0].period, kT);
  Epos2MotionRegulatorSettings bad = g;
  bad.offset = kT;
  EXPECT_THROW(Epos2MotionRegulator("drive", bad), systems::ParameterError);
}

TEST(Epos2MotionRegulatorTest, TunedPlacesTheClosedLoopPoles) {
  // J s³ + (b + K K_d) s² + K K_p s + K K_i = J (s + ω_p)³, and J s² + (b + K K_p,v) s + K K_i,v =
  // J (s + ω_v)² on the rigid joint J θ̈ + b θ̇ = K i.
  const double J = 0.02, b = 0.03, K = 1.5, wp = 50.0, wv = 120.0;
  const auto s = Epos2MotionRegulatorSettings::Tuned(J, b, K, wp, wv, 7.0);
  EXPECT_NEAR(b + K * s.position_kd, J * 3 * wp, 1e-12);
  EXPECT_NEAR(K * s.position_kp, J * 3 * wp * wp, 1e-9);
  EXPECT_NEAR(K * s.position_ki, J * wp * wp * wp, 1e-7);
  EXPECT_NEAR(b + K * s.velocity_kp, J * 2 * wv, 1e-12);
  EXPECT_NEAR(K * s.velocity_ki, J * wv * wv, 1e-9);
  EXPECT_DOUBLE_EQ(s.velocity_feedforward, b / K);
  EXPECT_DOUBLE_EQ(s.acceleration_feedforward, J / K);
  EXPECT_EQ(s.current_limit, 7.0);
  EXPECT_THROW(Epos2MotionRegulatorSettings::Tuned(0.0, b, K, wp, wv, 7.0),
               systems::ParameterError);
  EXPECT_THROW(Epos2MotionRegulatorSettings::Tuned(J, -1.0, K, wp, wv, 7.0),
               systems::ParameterError);
  // The struct's defaults are Tuned() for the default wrist, to five digits.
  const GearedMotorParameters motor;
  const auto wrist = Epos2MotionRegulatorSettings::Tuned(
      0.005 + motor.ReflectedInertia(), 0.02, motor.JointTorquePerAmpere(),
      2 * std::numbers::pi * 10, 2 * std::numbers::pi * 20, 6.0);
  const Epos2MotionRegulatorSettings d;
  for (auto [a, e] : std::array<std::pair<double, double>, 7>{
           {{d.position_kp, wrist.position_kp},
            {d.position_ki, wrist.position_ki},
            {d.position_kd, wrist.position_kd},
            {d.velocity_kp, wrist.velocity_kp},
            {d.velocity_ki, wrist.velocity_ki},
            {d.velocity_feedforward, wrist.velocity_feedforward},
            {d.acceleration_feedforward, wrist.acceleration_feedforward}}})
    EXPECT_NEAR(a, e, 1e-4 * e);
}

// The model runs the driver's modes (one vocabulary, hardware/epos2/epos2_mode.h), except the
// drive's own trajectory generator.
TEST(Epos2MotionRegulatorTest, ModesAreTheDriversAndProfilePositionIsNotModelled) {
  EXPECT_EQ(hardware::epos2::Epos2ModeKey(hardware::epos2::Epos2Mode::kVelocity), "velocity");
  EXPECT_EQ(static_cast<int>(hardware::epos2::Epos2Mode::kCurrent), -3);  // 0x6060's code
  Epos2MotionRegulatorSettings s = Gains(hardware::epos2::Epos2Mode::kPosition);
  s.mode = hardware::epos2::Epos2Mode::kProfilePosition;
  try {
    Epos2MotionRegulator r("drive", s);
    FAIL();
  } catch (const systems::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("profile position mode (1) is not modelled; allowed: "
                                         "position, velocity, current"),
              std::string::npos)
        << e.what();
  }
}

TEST(Epos2MotionRegulatorTest, RefusesBadGainsNamingThem) {
  auto refuse = [](Epos2MotionRegulatorSettings s) {
    try {
      Epos2MotionRegulator r("drive", s);
    } catch (const systems::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Epos2MotionRegulatorSettings s = Gains(hardware::epos2::Epos2Mode::kPosition);
  s.position_kd = -1.0;
  EXPECT_NE(refuse(s).find("Epos2MotionRegulator 'drive': position_kd [A s/rad] = -1"),
            std::string::npos)
      << refuse(s);
  s = Gains(hardware::epos2::Epos2Mode::kPosition);
  s.current_limit = 0.0;
  EXPECT_NE(refuse(s).find("current_limit [A] = 0"), std::string::npos) << refuse(s);
  s = Gains(hardware::epos2::Epos2Mode::kPosition);
  s.period = -1e-3;
  EXPECT_NE(refuse(s).find("period [s]"), std::string::npos) << refuse(s);
}

// The whole simulated drive (motion regulator → current regulator → motor → joint) in position
// mode, rotor inertia in the joint, no load.
struct Drive {
  std::unique_ptr<systems::Diagram> diagram;
  systems::InputPort<double> setpoint;
  systems::OutputPort<double> angle, current, voltage, demand;
};

Drive BuildDrive(const Epos2MotionRegulatorSettings& motion, const GearedMotorParameters& motor,
                 double J_link, double b) {
  systems::DiagramBuilder builder("drive");
  auto* reg = builder.AddSystem<Epos2MotionRegulator>("motion", motion);
  auto* cur = builder.AddSystem<Epos2CurrentRegulator>(
      "current", Epos2CurrentRegulatorSettings::Tuned(
                     motor, Epos2CurrentRegulatorSettings::kDefaultBandwidth, 24.0));
  auto* m = builder.AddSystem<GearedMotor>("motor", motor);
  auto* joint =
      builder.AddSystem<SingleJointPlant>("joint", J_link + motor.ReflectedInertia(), b, 0.0);
  builder.Connect(joint->get_angle_output(), reg->get_angle_input());
  builder.Connect(joint->get_angular_velocity_output(), reg->get_angular_velocity_input());
  builder.Connect(reg->get_current_demand_output(), cur->get_current_demand_input());
  builder.Connect(m->get_current_output(), cur->get_current_input());
  builder.Connect(cur->get_voltage_output(), m->get_voltage_input());
  builder.Connect(joint->get_angular_velocity_output(), m->get_angular_velocity_input());
  builder.Connect(m->get_joint_torque_output(), joint->get_motor_torque_input());
  Drive d;
  d.setpoint = builder.ExportInput(reg->get_setpoint_input(), "setpoint");
  const auto external = builder.ExportInput(joint->get_external_torque_input(), "external");
  (void)external;
  d.angle = joint->get_angle_output();
  d.current = m->get_current_output();
  d.voltage = cur->get_voltage_output();
  d.demand = reg->get_current_demand_output();
  d.diagram = builder.Build();
  return d;
}

// Runs the drive from rest with the setpoint 0 until t_step, then `step`; returns θ at every
// millisecond from t_step on.
std::vector<double> StepResponse(const Drive& d, double step, double t_step, double t_final) {
  auto context = d.diagram->CreateDefaultContext();
  context->FixInputPort(d.setpoint, 0.0);
  context->FixInputPort(d.diagram->GetInputPort<double>("external"), 0.0);
  systems::SimulatorConfig config;
  config.integrator = systems::IntegratorKind::kRk4;
  config.settings.fixed_step = 1e-5;
  systems::Simulator sim(*d.diagram, std::move(context), config);
  // Up to just before the tick at t_step, so that the tick sees the step.
  EXPECT_TRUE(sim.AdvanceTo(t_step - 1e-5).ok());
  sim.context().FixInputPort(d.setpoint, step);
  systems::Logger log(1e-3);
  log.AddPort(d.angle, "theta");
  sim.AddLogger(&log);
  EXPECT_TRUE(sim.AdvanceTo(t_final).ok());
  std::vector<double> theta;
  const std::vector<double> t = log.Column("t"), all = log.Column("theta");
  for (size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_step - 1e-9) theta.push_back(all[k]);
  return theta;
}

// The step response against the continuous design it was tuned for: with an ideal current loop,
// no friction and no feed-forward, the PID closes as (K_d s² + K_p s + K_i) K/(J (s + ω)³)
// = 1 − s³/(s + ω)³, whose step response is 1 − e^{−ωt}(1 − 2ωt + (ωt)²/2). The real drive samples
// at 1 kHz (and its current loop lags by ≈ 0.2 ms); its deviation from the design is O(ωT), so it
// must stay within 2 ωT of the step (measured: 1.6 ωT = 9.9 % at 1 ms, 5.4 % at 0.5 ms) and halve
// (within 30 %) when the regulator runs twice as fast.
TEST(Epos2MotionRegulatorTest, PositionStepFollowsTheContinuousDesignToSamplingOrder) {
  const GearedMotorParameters motor;
  const double J = 0.005 + motor.ReflectedInertia(), w = 2 * std::numbers::pi * 10;
  const double step = 1e-3;  // small enough that the D kick (K_d step/T ≈ 2.4 A) is not clamped
  double previous_error = 0;
  for (double T : {1e-3, 5e-4}) {
    Epos2MotionRegulatorSettings s =
        Epos2MotionRegulatorSettings::Tuned(J, 0.0, motor.JointTorquePerAmpere(), w, 4 * w, 6.0);
    s.velocity_feedforward = s.acceleration_feedforward = 0.0;
    s.period = T;
    const Drive d = BuildDrive(s, motor, 0.005, 0.0);
    const std::vector<double> theta = StepResponse(d, step, 0.01, 0.21);
    double worst = 0;
    for (size_t k = 0; k < theta.size(); ++k) {
      const double t = 1e-3 * static_cast<double>(k), wt = w * t;
      const double design = step * (1.0 - std::exp(-wt) * (1.0 - 2.0 * wt + wt * wt / 2.0));
      worst = std::max(worst, std::abs(theta[k] - design));
    }
    EXPECT_LT(worst, 2 * w * T * step) << "T = " << T;
    if (previous_error > 0) {
      EXPECT_LT(worst, 0.65 * previous_error) << "T = " << T;
      EXPECT_GT(worst, 0.35 * previous_error) << "T = " << T;
    }
    previous_error = worst;
    EXPECT_NEAR(theta.back(), step, 1e-3 * step);  // the integral removes any offset
  }
}

// The same drive against an independent, hand-fused computation of the same equations: RK4 on
// (i, θ, θ̇) with the voltage held, the PI at 10 kHz and the PID + feed-forward at 1 kHz, written
// out here without the framework. A smooth setpoint exercises the feed-forward.
TEST(Epos2MotionRegulatorTest, DriveMatchesAHandFusedComputation) {
  const GearedMotorParameters motor;
  const double J_link = 0.005, b = 0.02, J = J_link + motor.ReflectedInertia();
  const double K = motor.JointTorquePerAmpere();
  Epos2MotionRegulatorSettings s = Epos2MotionRegulatorSettings::Tuned(
      J, b, K, 2 * std::numbers::pi * 10, 2 * std::numbers::pi * 20, 6.0);
  const Drive d = BuildDrive(s, motor, J_link, b);
  const auto cs = Epos2CurrentRegulatorSettings::Tuned(
      motor, Epos2CurrentRegulatorSettings::kDefaultBandwidth, 24.0);

  // The setpoint: θ_d(t_k) = 0.2 sin(2π t_k) held per millisecond, fed to both.
  auto setpoint = [](int k) { return 0.2 * std::sin(2 * std::numbers::pi * 1e-3 * k); };
  auto context = d.diagram->CreateDefaultContext();
  context->FixInputPort(d.diagram->GetInputPort<double>("external"), 0.0);
  systems::SimulatorConfig config;
  config.integrator = systems::IntegratorKind::kRk4;
  config.settings.fixed_step = 2.5e-5;
  systems::Simulator sim(*d.diagram, std::move(context), config);

  // Fused reference state.
  double i = 0, th = 0, w = 0;                 // plant
  double I_c = 0, u = 0;                       // current regulator
  double I_p = 0, e_prev = 0, s1 = 0, s2 = 0;  // motion regulator
  int history = 0;
  double i_d = 0;
  const double h = 2.5e-5;
  auto rhs = [&](double ii, double ww, double uu, double* di, double* dw) {
    *di = (uu - motor.resistance * ii - motor.torque_constant * motor.gear_ratio * ww) /
          motor.inductance;
    *dw = (K * ii - b * ww) / J;
  };
  double worst_theta = 0, worst_current = 0;
  for (int k = 0; k <= 500; ++k) {  // 0.5 s
    // The simulator integrates to t_k and runs the events of t_k with this setpoint; the plant's
    // state at t_k is the fused one's before its events.
    const double sp = setpoint(k);
    sim.context().FixInputPort(d.setpoint, sp);
    ASSERT_TRUE(sim.AdvanceTo(1e-3 * k).ok());
    sim.context().EvalOutputs();
    worst_theta = std::max(worst_theta, std::abs(sim.context().GetOutput(d.angle) - th));
    worst_current = std::max(worst_current, std::abs(sim.context().GetOutput(d.current) - i));
    // Motion regulator at t_k.
    const double e = sp - th;
    const double rate = history >= 1 ? (sp - s1) / kT : 0.0;
    const double accel = history >= 2 ? (sp - 2 * s1 + s2) / (kT * kT) : 0.0;
    const double v = s.position_kp * e + s.position_ki * I_p +
                     s.position_kd * (history >= 1 ? (e - e_prev) / kT : 0.0) +
                     s.velocity_feedforward * rate + s.acceleration_feedforward * accel;
    i_d = std::clamp(v, -s.current_limit, s.current_limit);
    if (std::abs(v) <= s.current_limit || v * e < 0) I_p += kT * e;
    e_prev = e;
    s2 = s1;
    s1 = sp;
    history = std::min(history + 1, 2);
    for (int j = 0; j < 10; ++j) {  // the current regulator at t_k + j·0.1 ms, then the plant
      const double ec = i_d - i;
      const double vc = cs.kp * ec + cs.ki * I_c;
      u = std::clamp(vc, -cs.max_voltage, cs.max_voltage);
      if (std::abs(vc) <= cs.max_voltage || vc * ec < 0) I_c += cs.period * ec;
      for (int n = 0; n < 4; ++n) {  // RK4 over 0.1 ms in steps of h
        double k1i, k1w, k2i, k2w, k3i, k3w, k4i, k4w;
        rhs(i, w, u, &k1i, &k1w);
        rhs(i + h / 2 * k1i, w + h / 2 * k1w, u, &k2i, &k2w);
        rhs(i + h / 2 * k2i, w + h / 2 * k2w, u, &k3i, &k3w);
        rhs(i + h * k3i, w + h * k3w, u, &k4i, &k4w);
        th += h / 6 * (w + 2 * (w + h / 2 * k1w) + 2 * (w + h / 2 * k2w) + w + h * k3w);
        i += h / 6 * (k1i + 2 * k2i + 2 * k3i + k4i);
        w += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
      }
    }
  }
  // The same arithmetic in another order: round-off (measured 6e-16 rad, 3e-13 A).
  EXPECT_LT(worst_theta, 1e-12);
  EXPECT_LT(worst_current, 1e-9);
  // And the drive does what it is for: with the feed-forward the setpoint-to-angle transfer is 1
  // in continuous time, so the sine is followed to the differencing's O((ωT)²): 1e-4 of the
  // amplitude (measured 3e-5).
  EXPECT_LT(std::abs(th - setpoint(501)), 1e-4 * 0.2);
}

}  // namespace
}  // namespace forcesync::plants
