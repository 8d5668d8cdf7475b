#pragma once

#include <cstdint>
#include <memory>
#include <numbers>
#include <string>

#include "control/joint_computed_torque_current.h"
#include "diagrams/rig_config.h"
#include "hardware/epos2/epos2_mode.h"
#include "plants/epos2_current_regulator.h"
#include "plants/epos2_motion_regulator.h"
#include "plants/geared_motor.h"

namespace forcesync::diagrams {

/// The paper's experiment (Section 5.2): the wrist joint of the robot "Nancy" driven by a Maxon
/// EPOS2, guided by a hand, in joint space (angle θ [rad] and external torque τ [N m] where the arm
/// has x and f). Besides the shared settings (`loop`, with the experiment's values: M_d = 0.01,
/// C_d = 0.8, G_d = 0; γ = 0.06 adaptive, 0.36 learning with T = 12.6 s, NN p = 10, η = 1, μ = 0,
/// γ = 0.01; the controller at 1 kHz): the joint and its motor, the simulated EPOS2's regulators
/// and operating mode, the intention's minimum-jerk curves, and the drive setpoint of the velocity
/// and current modes. Ours where the paper is silent (docs/wrist_experiment.md gives each with its
/// reason). Units SI. Keys: `forcesync keys --rig wrist`.
class WristConfig final : public RigConfig {
 public:
  static constexpr double kDegree = std::numbers::pi / 180.0;
  static constexpr double kDefaultJointInertia = 0.005;  ///< [kg m²], link + hand + sensor
  static constexpr double kDefaultJointFriction = 0.02;  ///< [N m s/rad]
  static constexpr double kDefaultPositionBandwidth = 2.0 * std::numbers::pi * 10.0;  ///< [rad/s]
  static constexpr double kDefaultVelocityBandwidth = 2.0 * std::numbers::pi * 20.0;  ///< [rad/s]
  static constexpr double kDefaultCurrentLimit = 6.0;                                 ///< [A]

  WristConfig();

  // The joint: SingleJointPlant with J = joint_inertia + motor.ReflectedInertia().
  double joint_inertia = kDefaultJointInertia;    ///< J_link [kg m²] > 0 (without the rotor)
  double joint_friction = kDefaultJointFriction;  ///< b [N m s/rad] ≥ 0 (joint side, gear included)
  plants::GearedMotorParameters motor;            ///< winding and transmission

  // The simulated EPOS2.
  hardware::epos2::Epos2Mode drive_mode = hardware::epos2::Epos2Mode::kPosition;
  /// The 10 kHz current regulator; default Tuned(motor, 2π·1 kHz, 24 V).
  plants::Epos2CurrentRegulatorSettings current_regulator = DefaultCurrentRegulator();
  /// The 1 kHz position/velocity regulator (its `mode` is drive_mode's); default Tuned() on the
  /// default joint, 2π·10 Hz / 2π·20 Hz, 6 A.
  plants::Epos2MotionRegulatorSettings motion_regulator = DefaultMotionRegulator();

  /// The loop's timing on the robot (timing.*; docs/running_on_the_robot.md, "The robot's timing
  /// in the model"). Off by default: the controller sees the joint at its tick and the drive takes
  /// the command at drive.latency after it.
  struct Timing {
    int angle_delay = 0;     ///< ticks the angle and velocity the controller gets are old, 0–1000
    double jitter = 0.0;     ///< ± [s] uniform per tick around drive.latency, ≥ 0
    std::uint64_t seed = 1;  ///< of the jitter
    std::string from;        ///< a latency.csv of `forcesync hardware`: its command_us per tick
    /// Whether the command's latency varies per tick (a CommandLatency block in the world).
    bool VaryingLatency() const { return jitter > 0.0 || !from.empty(); }
  };
  Timing timing;

  // Intention θ_h(t).
  double start_angle = 0.0;              ///< point-to-point start (and the joint's) [rad]
  double target_angle = 25.0 * kDegree;  ///< point-to-point target [rad] (≈ 25°, Fig. 14)
  double move_start = 0.0;               ///< point-to-point: the minimum-jerk move starts [s] ≥ 0
  double move_duration = 2.0;            ///< and lasts [s] > 0
  double angle1 = -5.0 * kDegree;  ///< periodic/arbitrary: the first target (and the start) [rad]
  double angle2 = 10.0 * kDegree;  ///< periodic/arbitrary: the second target [rad]
  double period = 12.6;            ///< periodic/arbitrary: forward and back every T [s] > 0
  double stroke_duration = 0.6;    ///< each stroke's minimum-jerk move [s], in (0, T/2]

  // The controller's drive setpoint in velocity and current mode.
  double velocity_position_gain = 20.0;  ///< k_θ [1/s] ≥ 0 of JointVelocitySetpoint
  /// Current mode: the controller's own joint model and its PD gains (default: the default
  /// simulated joint exactly, ω = 30 rad/s, ζ = 1). Like the drive's tuning above, it does not
  /// follow later changes of joint.* or motor.*: on a rig these are set once, and a mismatch is a
  /// model error worth studying.
  control::JointComputedTorqueSettings computed_torque = DefaultComputedTorque();

  static plants::Epos2CurrentRegulatorSettings DefaultCurrentRegulator();
  static plants::Epos2MotionRegulatorSettings DefaultMotionRegulator();
  static control::JointComputedTorqueSettings DefaultComputedTorque();
  /// rk4 step 5e-5 s (two per current-regulator tick); for CVODE and dopri5: rtol 1e-4, atol
  /// 1e-7, first step after each event 1e-4 s (one current-regulator tick).
  static systems::IntegratorSettings DefaultIntegratorSettings();

  /// J_link + N² J_rotor [kg m²]: the inertia the joint's rigid body has.
  double TotalJointInertia() const { return joint_inertia + motor.ReflectedInertia(); }

  std::string_view rig_name() const override { return "wrist"; }
  std::unique_ptr<RigConfig> Clone() const override { return std::make_unique<WristConfig>(*this); }
  std::unique_ptr<RigConfig> Defaults() const override { return std::make_unique<WristConfig>(); }
  std::string VaryingTickMap() const override;
  const config::KeyTable<RigConfig>& Keys() const override;
  InteractionUnits units() const override { return InteractionUnits::Joint(); }
  /// 12 s point-to-point (Figs. 14–15), six periods periodic (the paper's "6th iteration"), one
  /// period arbitrary.
  double EffectiveDuration() const override;
  std::string DurationSource() const override;
  std::string DurationKey() const override;
  /// intention.period.
  double IntentionPeriod() const override { return period; }
  std::string IntentionPeriodSource() const override;
  /// The joint's (and the controller's) start angle: start_angle (point-to-point) or angle1.
  double StartPosition() const override;
  IntentionSpec Intention() const override;
  /// The controller's, and the simulated drive's current regulator (10 kHz) and motion regulator.
  std::vector<std::pair<std::string, double>> Clocks() const override;

 private:
  void ValidateRig() const override;
};

/// `config` as the wrist's (std::invalid_argument if it is another rig's).
const WristConfig& AsWrist(const RigConfig& config);
WristConfig& AsWrist(RigConfig& config);

}  // namespace forcesync::diagrams
