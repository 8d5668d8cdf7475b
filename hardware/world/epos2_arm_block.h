#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "hardware/epos2/epos2_drive.h"
#include "hardware/world/command_gate.h"
#include "hardware/world/joint_drive_train.h"
#include "hardware/world/two_link_kinematics.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::hardware::world {

/// The joints of a planar two-link arm behind two maxon EPOS2 on one CANopen bus, as one block with
/// the ports of the simulated arm world (diagrams/arm_world.h, arm_ports), issue 17:
///
///                  ┌──────────────────────┐──▶ joint_state    Vector4d [q1, q2 rad, q̇1, q̇2 rad/s]
///   joint_torque ─▶│    Epos2ArmBlock     │──▶ tip_position   Vector2d [m]    X = φ(q), (1)
///    (or q_d)      │ (2 × EPOS2, CANopen) │──▶ tip_velocity   Vector2d [m/s]  Ẋ = J(q) q̇, (2)
///                  └──────────────────────┘──▶ motor_current  Vector2d [A]    0x6078 of each
///                                          ──▶ drive_state    Vector2d (each Cia402State code)
///
/// The command: in current mode (−3, the paper's arm: the adaptive inner loop (6) commands joint
/// torques) the input is joint_torque Vector2d [N m], and each joint's motor current is
/// i_j = τ_j / (η_j N_j k_t,j) through its JointDriveTrain (the drive's units turn it into mA and
/// its direction); in position mode (drives that close their own loops: the controller's outer
/// loop and inverse kinematics only) the input is q_d Vector2d [rad], sent as each joint's
/// position setpoint. Both drives are in the same mode.
///
/// Discrete at the controller's period, offset 0. Its update reads no input
/// (Feedthrough::None()), so it runs first in the tick: it latches both drives' newest feedback
/// (the TPDOs the rig's poll of this tick delivered) and the forward kinematics of `geometry`
/// into the cache. Its publish — after every update of the tick, so it sees the controller's
/// command of THIS tick — hands both setpoints to the CommandGate at once and acts on the one
/// decision: every setpoint by each drive's RPDO1, or every drive's quick stop by RPDO2. State:
/// none. Cache (12): [q (2), q̇ (2), X (2), Ẋ (2), i (2), state (2)]. Structural parameters: the
/// two drives (in the joints' order, their mode current or position), their drive trains
/// (Problems() empty), the arm's link lengths (TwoLinkKinematics, Problems() empty), the gate, the
/// period > 0 [s]; drives and gate must outlive the block.
class Epos2ArmBlock final : public systems::LeafSystem {
 public:
  Epos2ArmBlock(std::string name, std::array<epos2::Epos2Drive*, 2> drives,
                const std::array<JointDriveTrain, 2>& trains, const TwoLinkKinematics& geometry,
                CommandGate& gate, double period);

  /// joint_torque [N m] (current mode) or q_d [rad] (position mode).
  const systems::InputPort<Eigen::Vector2d>& get_command_input() const { return command_; }
  const systems::OutputPort<Eigen::Vector4d>& get_joint_state_output() const { return state_; }
  const systems::OutputPort<Eigen::Vector2d>& get_tip_position_output() const { return tip_; }
  const systems::OutputPort<Eigen::Vector2d>& get_tip_velocity_output() const { return tip_v_; }
  const systems::OutputPort<Eigen::Vector2d>& get_motor_current_output() const { return current_; }
  const systems::OutputPort<Eigen::Vector2d>& get_drive_state_output() const { return drive_; }
  bool current_mode() const { return current_mode_; }

 private:
  void Latch(const systems::Context& c, std::span<double> state) const;
  void Publish(const systems::Context& c) const;

  std::array<epos2::Epos2Drive*, 2> drives_;
  std::array<JointDriveTrain, 2> trains_;
  TwoLinkKinematics arm_;
  CommandGate& gate_;
  bool current_mode_;
  systems::InputPort<Eigen::Vector2d> command_;
  systems::OutputPort<Eigen::Vector4d> state_;
  systems::OutputPort<Eigen::Vector2d> tip_, tip_v_, current_, drive_;
};

}  // namespace forcesync::hardware::world
