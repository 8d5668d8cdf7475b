#pragma once

#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/plot_renderer.h"
#include "diagrams/estimator_factory.h"
#include "diagrams/force_sensor_chain.h"
#include "diagrams/intention_source.h"
#include "diagrams/study_cases.h"
#include "plants/epos2_current_regulator.h"
#include "plants/epos2_motion_regulator.h"
#include "plants/geared_motor.h"
#include "control/joint_computed_torque_current.h"
#include "control/learning_estimator.h"
#include "control/rbf_estimator.h"
#include "systems/simulation/integrator.h"

namespace forcesync::diagrams {

/// Everything that defines one run of the paper's experiment (Section 5.2) in simulation: the wrist
/// joint of the robot "Nancy" driven by a Maxon EPOS2, guided by a hand, in joint space (angle θ
/// [rad] and external torque τ [N m] where the arm has x and f). Defaults: the paper's values where
/// it gives them (M_d = 0.01, C_d = 0.8, G_d = 0; γ = 0.06 point-to-point, 0.36 periodic with
/// T = 12.6 s, NN p = 10, η = 1, μ = 0, γ = 0.01; the controller at 1 kHz), ours elsewhere
/// (docs/wrist_experiment.md gives each with its reason). Units SI. Validate() refuses every
/// out-of-range value naming its dotted key (SetValue's and the CLI's), the value and the range.
struct WristLoopConfig {
  static constexpr double kDegree = std::numbers::pi / 180.0;
  static constexpr double kDefaultJointInertia = 0.005;  ///< [kg m²], link + hand + sensor
  static constexpr double kDefaultJointFriction = 0.02;  ///< [N m s/rad]
  static constexpr double kDefaultPositionBandwidth = 2.0 * std::numbers::pi * 10.0;  ///< [rad/s]
  static constexpr double kDefaultVelocityBandwidth = 2.0 * std::numbers::pi * 20.0;  ///< [rad/s]
  static constexpr double kDefaultCurrentLimit = 6.0;                                 ///< [A]
  /// The most samples the learning law's memory (one period, T/dt) may hold.
  static constexpr double kMaxLearningSamples = 1e6;

  Scenario scenario = Scenario::kPointToPoint;
  Controller controller = Controller::kAdaptive;
  /// [s] ≥ 0; 0 = the scenario's: 12 s point-to-point (Figs. 14–15), six periods periodic (the
  /// paper's "6th iteration"), one period arbitrary.
  double duration = 0.0;            ///< run.duration; 0 or [1e-6, 1e6] s
  double controller_period = 1e-3;  ///< controller.period dt [s] of every controller block
  double log_period = 1e-3;         ///< log.period [s] between trajectory rows, > 0

  // The joint: SingleJointPlant with J = joint_inertia + motor.ReflectedInertia().
  double joint_inertia = kDefaultJointInertia;    ///< J_link [kg m²] > 0 (without the rotor)
  double joint_friction = kDefaultJointFriction;  ///< b [N m s/rad] ≥ 0 (joint side, gear included)
  plants::GearedMotorParameters motor;            ///< winding and transmission

  // The simulated EPOS2.
  plants::Epos2OperatingMode drive_mode = plants::Epos2OperatingMode::kPosition;
  /// The 10 kHz current regulator; default Tuned(motor, 2π·1 kHz, 24 V).
  plants::Epos2CurrentRegulatorSettings current_regulator = DefaultCurrentRegulator();
  /// The 1 kHz position/velocity regulator (its `mode` is drive_mode's); default Tuned() on the
  /// default joint, 2π·10 Hz / 2π·20 Hz, 6 A.
  plants::Epos2MotionRegulatorSettings motion_regulator = DefaultMotionRegulator();

  // Human limb, joint space: τ = c_h θ̇ + k_h (θ − θ_h) − (k1 θ − k2 θ̇)/(1 + θ² + θ̇²).
  double c_h = 0.1;  ///< [N m s/rad] ≥ 0
  double k_h = 2.0;  ///< [N m/rad] > 0
  double k1 = 0.02;  ///< [N m/rad] ≥ 0
  double k2 = 0.01;  ///< [N m s/rad] ≥ 0

  // Intention θ_h(t).
  double start_angle = 0.0;              ///< point-to-point start (and the joint's) [rad]
  double target_angle = 25.0 * kDegree;  ///< point-to-point target [rad] (≈ 25°, Fig. 14)
  double move_start = 0.0;               ///< point-to-point: the minimum-jerk move starts [s] ≥ 0
  double move_duration = 2.0;            ///< and lasts [s] > 0
  double angle1 = -5.0 * kDegree;  ///< periodic/arbitrary: the first target (and the start) [rad]
  double angle2 = 10.0 * kDegree;  ///< periodic/arbitrary: the second target [rad]
  double period = 12.6;            ///< periodic/arbitrary: forward and back every T [s] > 0
  double stroke_duration = 0.6;    ///< each stroke's minimum-jerk move [s], in (0, T/2]
  /// A recorded intention (CSV "t,x_h" with x_h in rad) replacing the scenario's curve; "" = none.
  std::string intention_csv;

  /// plots.renderer: what draws the PNG figures of the run (the CSV and the results do not depend
  /// on it): in process (default) or gnuplot.
  analysis::PlotRenderer plots_renderer = analysis::PlotRenderer::kBuiltin;

  /// The torque sensor at the wrist (ideal by default).
  SensorSettings sensor;

  // Impedance model (12) in joint space.
  double m_d = 0.01;  ///< M_d [N m s²/rad] > 0
  double c_d = 0.8;   ///< C_d [N m s/rad] > 0
  double g_d = 0.0;   ///< G_d [N m/rad] ≥ 0

  // Intention estimators: the paper's experiment gives one γ per law.
  double adaptive_gamma = 0.06;  ///< γ of (18) [rad/(N m s)] > 0
  double learning_gamma = 0.36;  ///< γ of (20) [rad/(N m)] > 0
  double nn_gamma = 0.01;        ///< γ of (21) [rad/(N m s)] > 0
  double learning_period = 0.0;  ///< T of (20) [s]; 0 = `period`; a whole number of dt
  control::LearningSeed learning_seed = control::LearningSeed::kImpedance;
  /// The network of (21): input scaling, ε, constant basis. Without centres or grid levels (the
  /// default) it gets nn_bases Gaussians centred at μ = 0 of the scaled input, width nn_width.
  control::RbfNetwork network = PaperNetwork();
  int nn_bases = 10;      ///< p, 1..RbfEstimator::kMaxBases
  double nn_width = 1.0;  ///< η (scaled input units) > 0
  /// If set, replaces the built-in estimator of the adaptive/learning/nn controllers (C++ only).
  EstimatorFactory estimator_factory;

  double shaper_omega = 25.0;  ///< reference shaper natural frequency [rad/s] > 0

  // The controller's drive setpoint in velocity and current mode.
  double velocity_position_gain = 20.0;  ///< k_θ [1/s] ≥ 0 of JointVelocitySetpoint
  /// Current mode: the controller's own joint model and its PD gains (default: the default
  /// simulated joint exactly, ω = 30 rad/s, ζ = 1). Like the drive's tuning above, it does not
  /// follow later changes of joint.* or motor.*: on a rig these are set once, and a mismatch is a
  /// model error worth studying.
  control::JointComputedTorqueSettings computed_torque = DefaultComputedTorque();

  double torque_threshold = 0.01;  ///< [N m] > 0: the metrics' "time below"

  /// rk4 by default: the 10 kHz current regulator restarts an error-controlled integrator every
  /// 0.1 ms, so CVODE's step control buys nothing (docs/wrist_experiment.md: rk4 at 50 µs matches
  /// CVODE Adams at rtol 1e-8 to 5e-9 N m, at a twentieth of the time).
  systems::IntegratorKind integrator = systems::IntegratorKind::kRk4;
  systems::IntegratorSettings settings = DefaultIntegratorSettings();

  static plants::Epos2CurrentRegulatorSettings DefaultCurrentRegulator();
  static plants::Epos2MotionRegulatorSettings DefaultMotionRegulator();
  static control::JointComputedTorqueSettings DefaultComputedTorque();
  /// Raw joint-space inputs (scales 1 N m, 1 rad, 1 rad/s, centres 0), a constant basis seeded
  /// with the start angle, ε = 1e-4 rad; no centres (see `network`).
  static control::RbfNetwork PaperNetwork();
  /// rk4 step 5e-5 s (two per current-regulator tick); for CVODE and dopri5: rtol 1e-4, atol
  /// 1e-7, first step after each event 1e-4 s (one current-regulator tick).
  static systems::IntegratorSettings DefaultIntegratorSettings();

  /// J_link + N² J_rotor [kg m²]: the inertia the joint's rigid body has.
  double TotalJointInertia() const { return joint_inertia + motor.ReflectedInertia(); }
  double EffectiveDuration() const;
  double EffectiveLearningPeriod() const;
  /// The joint's (and the controller's) start angle: start_angle (point-to-point) or angle1.
  double StartAngle() const;
  /// The intention θ_h(t) of the scenario (or the recorded one).
  IntentionSpec Intention() const;
  /// The network of (21) in effect (nn_bases centres at 0 unless `network` has its own).
  control::RbfNetwork EffectiveNetwork() const;
  /// The γ of the law `controller` names (adaptive_gamma, learning_gamma or nn_gamma; 0 for
  /// impedance).
  double Gamma() const;

  /// Refuses the config unless it can run: every key in its range (the key table's) and the
  /// whole-config checks (the drive's periods against the controller's, the stroke against the
  /// period, the learning period a whole number of ticks, a period of the intention and within
  /// kMaxLearningSamples, the integrator's settings). std::invalid_argument "<key> = <value> is
  /// out of range; allowed: …". (A rotary joint has no singular start pose.)
  void Validate() const;

  /// Sets one value by its dotted key ("human.k_h" = "3", "drive.mode" = "velocity") and returns
  /// its canonical name (the new name of a deprecated spelling, see PaperLoopConfig::SetValue).
  /// Throws std::invalid_argument naming the key and, for an unknown key, listing the known ones;
  /// for a bad value, saying what is allowed. The config is unchanged on error.
  std::string SetValue(std::string_view key, std::string_view value);
  /// Whether `key` is read by this config's run (its controller uses it, its condition holds).
  bool KeyInEffect(std::string_view key) const;
  struct KeyInfo {
    std::string key;
    std::string value;
    std::string help;
    std::string allowed;  ///< the allowed values
    std::string used_by;  ///< the controllers that read it, and when
  };
  /// Every key SetValue accepts, with its current value as text and its meaning.
  std::vector<KeyInfo> Keys() const;
};

}  // namespace forcesync::diagrams
