#pragma once

#include <span>
#include <string>
#include <string_view>

#include "hardware/epos2/epos2_mode.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::plants {

/// What the drive's power stage is asked to do when that is chosen at run time — the value of
/// Epos2MotionRegulator's optional `demand_kind` input (Epos2MotionRegulatorSettings::
/// demand_kind_input), as an emulated EPOS2 switches its power stage on and off, changes mode and
/// brakes on its quick-stop ramp in velocity.
enum class Epos2DemandKind {
  kPowerOff = 0,  ///< power stage off: no current demanded
  kPosition = 1,  ///< setpoint θ_d [rad], the position regulator
  kVelocity = 2,  ///< setpoint θ̇_d [rad/s], the velocity regulator
  kCurrent = 3,   ///< setpoint i_d [A], straight to the current regulator (limited)
};

/// The settings of Epos2MotionRegulator, in joint units (the drive's motor-side units are the
/// joint's through the gear ratio: a motor-side gain in A per motor radian is the joint-side gain
/// divided by N). The defaults are Tuned() for the default wrist, to five digits: J = 0.005 +
/// 50²·3.35e-6 kg m², b = 0.02 N m s/rad, 1.036 N m/A, 2π·10 Hz position and 2π·20 Hz velocity
/// bandwidth, 6 A.
struct Epos2MotionRegulatorSettings {
  /// Position, velocity or current mode (the model has no profile position mode: its
  /// trajectory generator is the drive's own).
  hardware::epos2::Epos2Mode mode = hardware::epos2::Epos2Mode::kPosition;
  double period = 1e-3;  ///< T [s], > 0: the EPOS2's 1 kHz position and velocity regulators
  /// [s], in [0, period): the phase of the drive's cycle after the controller's tick (the setpoint
  /// is read at k·period + offset). Models the transport of the setpoint (CAN, PDO).
  double offset = 0.0;
  double position_kp = 152.90;  ///< K_p [A/rad], ≥ 0
  double position_ki = 3202.4;  ///< K_i [A/(rad s)], ≥ 0
  double position_kd = 2.4142;  ///< K_d [A s/rad], ≥ 0
  double velocity_kp = 3.2254;  ///< K_p,v [A s/rad], ≥ 0
  double velocity_ki = 203.87;  ///< K_i,v [A/rad], ≥ 0
  /// K_ω [A s/rad] ≥ 0: the current for the speed-proportional load (viscous friction, b/(η N
  /// k_t)).
  double velocity_feedforward = 0.019305;
  /// K_α [A s²/rad] ≥ 0: the current for the inertia's acceleration (J/(η N k_t)).
  double acceleration_feedforward = 0.012910;
  double current_limit = 6.0;  ///< i_max [A] > 0: the demand is clamped to ±i_max
  /// false (default): the mode is `mode`, fixed. true: the block has a fourth input,
  /// `demand_kind` (Epos2DemandKind), read at every tick, and `mode` is not used (see the class
  /// comment). For an emulated drive whose power stage is switched at run time.
  bool demand_kind_input = false;

  /// Gains by pole placement on the rigid joint J θ̈ + b θ̇ = K_τ i (K_τ = η N k_t [N m/A]):
  /// - position PID: closed loop (s + ω_p)³: K_d = (3 ω_p J − b)/K_τ, K_p = 3 ω_p² J/K_τ,
  ///   K_i = ω_p³ J/K_τ (K_d clamped at 0);
  /// - velocity PI: closed loop (s + ω_v)²: K_p,v = (2 ω_v J − b)/K_τ, K_i,v = ω_v² J/K_τ;
  /// - feed-forward as maxon's application note "Position Regulation with Feed Forward" sets it:
  ///   K_ω = b/K_τ (current rising with speed), K_α = J/K_τ (current for the inertia).
  /// Throws systems::ParameterError on a non-positive J, K_τ, bandwidth or limit, or b < 0.
  static Epos2MotionRegulatorSettings Tuned(double inertia, double viscous_friction,
                                            double torque_per_ampere, double position_bandwidth,
                                            double velocity_bandwidth, double current_limit);
};

/// The EPOS2's position and velocity regulators, sampled at 1 kHz, producing the current demand
/// for the 10 kHz current regulator (Epos2CurrentRegulator). Our model of the firmware, per mode,
/// at tick j (t_j = j T + offset), with the setpoint s_j read at the tick:
///
///   position:  e_j = s_j − θ_j,
///              i_d = K_p e_j + K_i I_j + K_d (e_j − e_{j−1})/T + K_ω ṡ_j + K_α s̈_j,
///              ṡ_j = (s_j − s_{j−1})/T, s̈_j = (s_j − 2 s_{j−1} + s_{j−2})/T²;
///   velocity:  e_j = s_j − θ̇_j,  i_d = K_p,v e_j + K_i,v I_j + K_ω s_j + K_α (s_j − s_{j−1})/T;
///   current:   i_d = s_j;
///
/// then i_d is clamped to ±i_max and I_{j+1} = I_j + T e_j unless the clamp is active and e_j
/// pushes i_d further out (conditional integration). The differences use only the history the
/// block has seen (zero before the first one or two ticks), so nothing jumps at t = 0. The
/// position regulator is the EPOS2's single-loop structure (a PID cascaded with the fast current
/// loop, no velocity loop in between); its feed-forward acts on the rate of change of the setpoint
/// stream the drive receives (in Profile Position Mode the firmware's profile generator would
/// supply ṡ, s̈ instead).
///
///               ┌──────────────────────┐
///   setpoint ──▶│                      │
///   angle ─────▶│ Epos2MotionRegulator │──▶ current_demand   i_d [A], held over the tick
///   ang. vel. ─▶│  (mode, 1 kHz)       │
///               └──────────────────────┘
/// Inputs: setpoint double (rad, rad/s or A by mode; what the controller commands), angle θ
/// [rad], angular_velocity θ̇ [rad/s] (the joint's, as the drive's encoder measures it: exactly
/// here). Output: computed at the tick and held (Feedthrough::None().TimeInvariant()).
/// Numeric parameters: "position_kp", "position_ki", "position_kd", "velocity_kp",
/// "velocity_ki", "velocity_feedforward", "acceleration_feedforward" (all ≥ 0),
/// "current_limit" > 0; structural: mode, period > 0, offset in [0, period).
/// Discrete state (5): "integral" I, "previous_error" e_{j−1}, "previous_setpoint" s_{j−1},
/// "setpoint_before_previous" s_{j−2}, "history" (ticks seen, counting up to 2).
/// Cache (1): the held current demand.
///
/// With settings.demand_kind_input (the power stage switched at run time, as by an emulated
/// EPOS2's state machine): a fourth input `demand_kind` (Epos2DemandKind) chooses, at each tick,
/// the law above (position, velocity) or none; when it differs from the previous tick's, the state
/// starts again from zero (integral, differences, history), as the firmware initialises its
/// regulator when the power stage is switched on or the mode changes. The output then reads the
/// kind and the setpoint at once (Feedthrough::On({setpoint, demand_kind}).TimeInvariant()):
/// power off gives 0 A from the instant it is asked, current mode passes clamp(setpoint, ±i_max)
/// straight to the current regulator (the firmware hands a current-mode setpoint to its 10 kHz
/// current loop, not through the 1 kHz cycle), position and velocity give the held tick value.
/// A sixth state component, "demand_kind", holds the previous tick's kind (−1 before the first).
class Epos2MotionRegulator final : public systems::LeafSystem {
 public:
  explicit Epos2MotionRegulator(std::string name, const Epos2MotionRegulatorSettings& settings =
                                                      Epos2MotionRegulatorSettings{});

  const systems::InputPort<double>& get_setpoint_input() const { return setpoint_; }
  const systems::InputPort<double>& get_angle_input() const { return angle_; }
  const systems::InputPort<double>& get_angular_velocity_input() const { return velocity_; }
  /// Valid only with settings.demand_kind_input.
  const systems::InputPort<Epos2DemandKind>& get_demand_kind_input() const { return kind_; }
  const systems::OutputPort<double>& get_current_demand_output() const { return demand_; }
  hardware::epos2::Epos2Mode mode() const { return mode_; }
  double period() const { return period_; }

 private:
  void Update(const systems::Context& context, std::span<double> state) const;
  void CalcCurrentDemand(const systems::Context& context, double* i_d) const;

  hardware::epos2::Epos2Mode mode_;
  double period_;
  int kp_, ki_, kd_, kpv_, kiv_, kw_, ka_, limit_;
  systems::InputPort<double> setpoint_, angle_, velocity_;
  systems::InputPort<Epos2DemandKind> kind_;  // invalid unless settings.demand_kind_input
  systems::OutputPort<double> demand_;
};

}  // namespace forcesync::plants

namespace forcesync::systems {

/// An Epos2DemandKind on a port is one double, its code (0 off, 1 position, 2 velocity, 3 current).
template <>
struct PortTraits<plants::Epos2DemandKind> {
  static int Size(const plants::Epos2DemandKind&) { return 1; }
  static void Flatten(const plants::Epos2DemandKind& k, double* out) {
    *out = static_cast<double>(static_cast<int>(k));
  }
  static std::string ComponentName(int) { return ""; }
};

}  // namespace forcesync::systems
