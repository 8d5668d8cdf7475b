#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>

#include "emulation/arm_emulator_config.h"
#include "emulation/rig_emulator.h"
#include "emulation/rig_physics.h"
#include "emulation/world_stepper.h"
#include "systems/framework/diagram.h"

namespace forcesync::emulation {

/// The simulated arm of `forcesync simulate --rig arm` behind two emulated EPOS2 nodes: the world
/// of diagrams::BuildArmWorld (the closed-form two-link arm whatever arm.backend says, the
/// task-space human pushing the hand towards the intention x_h(t) of the arm's scenario, the
/// sensor model sensor.*), each joint driven by its own drive model, stepped by a WorldStepper
/// against the emulator's clock (config.arm.loop.integrator, .settings):
///
///   node j's demand ─▶ Epos2MotionRegulator j (1 kHz) ─i_j─▶ × η_j N_j k_t,j ─τ_j─┐
///                          ▲ q_j, q̇_j                                             ▼
///                          └──────────────── BuildArmWorld ◀── joint_torque (τ_1, τ_2)
///                                                 └─▶ f (sensed), X, q, …
///
/// A node's DriveDemand is its regulator's run-time demand kind and setpoint, as for the wrist:
/// power off → 0 A; position θ_d [rad] and velocity θ̇_d [rad/s] through the EPOS2's 1 kHz
/// regulators, tuned by Epos2MotionRegulatorSettings::Tuned for the joint's own inertia M_jj at
/// the start pose (no friction), 2π·10 Hz and 2π·20 Hz; current i_d [A] (current mode, −3)
/// straight through. The demand is clamped to jointJ.current_limit and the current loop is ideal
/// (the 10 kHz loop is much faster than the arm; no rotor inertia, no back-EMF limit): the joint's
/// torque is τ_j = η_j N_j k_t,j i_j, and node j measures q_j, q̇_j and i_j.
///
/// The Net F/T box at the hand reads the force the hand applies to the arm, F = (−f, 0) in the
/// task frame (f the sensor model's output, the paper's sign: f < 0 when the tip lags x_h), in
/// the frame config.frame names: task, or link2 (rotated by −(q1 + q2): F_x along the last link,
/// elbow → hand), F_z and the torques 0. A master recovers the task-space force through the
/// mounting and the arm's forward kinematics: f = −(R(q1 + q2) F_sensor)_x. Before Start() nobody
/// holds the handle: the box reads no force (a master's tare before the enable sees the sensor
/// unloaded, as on the robot), though the scenario's human would already pull at t = 0.
///
/// Joints: joint(j) is node j's DrivePhysics. The world advances when both joints have been
/// stepped over an interval (to the smaller of their step ends), with each joint's latest demand
/// held over it: the rig emulator advances every node before it polls any (RigPhysics), so in
/// each pass the world reaches "now" under both nodes' demands. Within one pass a node's demand
/// that changes between its 1 ms steps (a quick-stop ramp over a long pass gap) takes effect for
/// the steps the other node's stepping completes; normally a pass is one step. Clock and failure
/// as RigPhysics says; before Start() the arm rests at its start pose. Not thread-safe; Step()
/// allocates nothing.
class SimulatedArmPhysics final : public RigPhysics {
 public:
  /// The world's signals after the last step, SI units.
  struct State {
    double time = 0.0;
    Eigen::Vector2d q = Eigen::Vector2d::Zero();        ///< [rad]
    Eigen::Vector2d qdot = Eigen::Vector2d::Zero();     ///< [rad/s]
    Eigen::Vector2d tip = Eigen::Vector2d::Zero();      ///< X [m]
    Eigen::Vector2d current = Eigen::Vector2d::Zero();  ///< i_j [A], as clamped
    double force = 0.0;                                 ///< f as the sensor model gives it [N]
    double true_force = 0.0;                            ///< the limb's f [N]
    double intention = 0.0;                             ///< x_h [m]
    std::array<devices::DriveDemand, 2> demand;         ///< each node's latest
  };

  /// Validates `config` (std::invalid_argument naming the key) and builds the world.
  explicit SimulatedArmPhysics(const ArmEmulatorConfig& config);
  ~SimulatedArmPhysics() override;
  SimulatedArmPhysics(const SimulatedArmPhysics&) = delete;
  SimulatedArmPhysics& operator=(const SimulatedArmPhysics&) = delete;

  int joints() const override { return 2; }
  devices::DrivePhysics& joint(int i) override;
  void Start() override { started_ = true; }
  bool started() const override { return started_; }
  double time() const override { return state_.time; }
  const systems::SimulationStatus& status() const override { return stepper_->status(); }
  const plants::Epos2MotionRegulatorSettings& regulator() const override { return regulator_[0]; }
  hardware::netft::NetFtWrench SensorWrench() const override;
  void LogStart(EmulatorEventLog::Line& line) const override;
  void LogState(EmulatorEventLog::Line& line) const override;
  void LogSensorLoad(EmulatorEventLog::Line& line) const override;
  void LogSensorAxes(EmulatorEventLog::Line& line) const override;
  std::span<const LiveField> live_fields() const override;
  void LiveValues(std::span<double> out) const override;

  const State& state() const { return state_; }
  const systems::Diagram& world() const { return *world_; }

 private:
  class Joint;
  void StepJoint(int j, const devices::DriveDemand& demand, double dt_s);
  void ReadOutputs();

  ArmEmulatorConfig config_;
  std::array<plants::Epos2MotionRegulatorSettings, 2> regulator_;
  std::unique_ptr<systems::Diagram> world_;
  std::unique_ptr<WorldStepper> stepper_;
  std::array<systems::InputPort<double>, 2> setpoint_;
  std::array<systems::InputPort<plants::Epos2DemandKind>, 2> kind_;
  systems::OutputPort<Eigen::Vector4d> joint_state_;
  systems::OutputPort<Eigen::Vector2d> tip_;
  std::array<systems::OutputPort<double>, 2> current_;
  systems::OutputPort<double> force_, true_force_, intention_;
  std::array<std::unique_ptr<Joint>, 2> joints_;
  std::array<double, 2> joint_time_{0.0, 0.0};  // how far each node has stepped its joint [s]
  double world_time_ = 0.0;                     // how far the world has been advanced [s]
  bool started_ = false;
  State state_;
};

/// The arm's EmulatedRig from its config: SimulatedArmPhysics and its two nodes (jointJ.node_id,
/// the units of jointJ.*, serial numbers 0x1018:04 = J so that each node has an identity of its
/// own). Throws config::UsageError for an invalid config.
EmulatedRig ArmEmulatedRig(const ArmEmulatorConfig& config);

}  // namespace forcesync::emulation
