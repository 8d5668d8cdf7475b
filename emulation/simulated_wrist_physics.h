#pragma once

#include <memory>
#include <vector>

#include "diagrams/wrist_config.h"
#include "emulation/devices/drive_physics.h"
#include "emulation/world_stepper.h"
#include "systems/framework/diagram.h"
#include "systems/simulation/simulation_status.h"
#include "systems/simulation/simulator.h"

namespace forcesync::emulation {

/// The simulated wrist as the physical joint behind an emulated EPOS2: a
/// devices::DrivePhysics whose joint, motor, gear, drive regulators, human limb, intention
/// and torque sensor are the world of `forcesync simulate --rig wrist`, built by
/// BuildWristWorldWithDemandKind (the same blocks and wiring as BuildWristWorld) and stepped by a
/// Simulator with the config's integrator (rk4 at 50 µs by default).
///
///   Step(demand, dt) ─▶ drive_demand_kind, drive_setpoint ─▶ world ─▶ Measure(): θ, θ̇, i
///                                                              └──▶ state(): τ at the sensor, …
///
/// The Epos2NodeEmulator computes its power stage's demand (the firmware's job: mode, setpoint,
/// profile, quick-stop and fault-reaction ramps) and hands it over as a DriveDemand in joint-side
/// SI units; here it becomes the world's inputs, held over the step (zero-order hold):
///   kPowerOff → power off: the regulator idles and demands 0 A at once (the current loop takes
///               the winding's current to zero; the hand then moves a free joint);
///   kPosition → θ_d [rad] through the EPOS2's 1 kHz position regulator (Epos2MotionRegulator);
///   kVelocity → θ̇_d [rad/s] through its 1 kHz velocity regulator;
///   kCurrent  → i_d [A] straight to the 10 kHz current regulator (clamped to drive.current_limit).
/// When the kind changes the motion regulator starts again from zero, as the firmware does.
/// Step(d, dt) advances the world from t to t + dt by a WorldStepper: the events due at t + dt left
/// pending, so a regulator tick that falls exactly on a step's end runs with the next step's
/// demand (a demand given for [t, t + dt) is what every tick in that interval reads), and a step's
/// end within systems::SameInstant of one of the world's scheduled instants taken to be that
/// instant exactly, so the world's clock never drifts off its own tick grid (otherwise the tick
/// would run in the step that ends a hair after it, with that step's demand: one tick late). Fed
/// the setpoints of a `simulate --rig wrist` run tick by tick (dt = the controller period, demand
/// kind = drive.mode), the world therefore moves exactly as in that run.
///
/// Clock: the world's time starts at 0 (the joint at rest at config.StartPosition(), the intention
/// at θ_h(0)) and advances only by Step() once Start() was called; before, Step() only records the
/// demand (the hand waits, the joint is held where it is). The emulator calls Start() when its
/// drive is first enabled (or at once), so that the run and the intention share their t = 0.
///
/// State: the world's Context (in the WorldStepper). A step the simulator cannot complete (a NaN, a
/// failing integrator) latches: status() tells why, the world stays at its last good instant and
/// later steps do nothing. Step() allocates nothing. Not thread-safe: one thread steps it and
/// reads it (the emulator's).
class SimulatedWristPhysics final : public devices::DrivePhysics {
 public:
  /// The world's signals after the last step, joint-side SI units, the paper's sign for τ.
  struct State {
    double time = 0.0;              ///< world time t [s] since Start()
    double angle = 0.0;             ///< θ [rad]
    double angular_velocity = 0.0;  ///< θ̇ [rad/s]
    double motor_current = 0.0;     ///< i [A] (joint sign convention)
    double motor_voltage = 0.0;     ///< u [V], the power stage's
    double current_demand = 0.0;    ///< i_d [A] into the current regulator
    /// τ as the sensor measures it (sensor.* model, sampled at the controller's ticks) [N m]:
    /// the sample of the last tick before `time` (the tick at `time` itself is still pending).
    double sensor_torque = 0.0;
    double true_torque = 0.0;     ///< τ of the limb [N m]; the hand applies −τ to the joint
    double intention = 0.0;       ///< θ_h(t) [rad]
    devices::DriveDemand demand;  ///< the demand of the last step
  };

  /// Validates `config` (std::invalid_argument / systems::ParameterError naming the key) and
  /// builds the world. config.drive_mode and the controller's keys are not used.
  explicit SimulatedWristPhysics(const diagrams::WristConfig& config);
  ~SimulatedWristPhysics() override;
  SimulatedWristPhysics(const SimulatedWristPhysics&) = delete;
  SimulatedWristPhysics& operator=(const SimulatedWristPhysics&) = delete;

  /// dt_s > 0 (std::invalid_argument otherwise); see the class comment.
  void Step(const devices::DriveDemand& demand, double dt_s) override;
  /// θ, θ̇ and i of the last step: what the drive's encoder and current sensor read.
  devices::DriveMeasurement Measure() const override;

  /// The world's clock starts (idempotent).
  void Start() { started_ = true; }
  bool started() const { return started_; }
  const State& state() const { return state_; }
  /// ok() unless a step failed (then the world is frozen at status().time).
  const systems::SimulationStatus& status() const { return stepper_->status(); }
  const diagrams::WristConfig& config() const { return config_; }
  const systems::Diagram& world() const { return *world_; }

 private:
  void ReadOutputs();

  diagrams::WristConfig config_;
  std::unique_ptr<systems::Diagram> world_;
  std::unique_ptr<WorldStepper> stepper_;
  systems::InputPort<double> setpoint_;
  systems::InputPort<plants::Epos2DemandKind> kind_;
  systems::OutputPort<double> angle_, velocity_, current_, voltage_, current_demand_,
      sensor_torque_, true_torque_, intention_;
  bool started_ = false;
  State state_;
};

}  // namespace forcesync::emulation
