#pragma once

#include <Eigen/Core>
#include <string>

#include "hardware/world/joint_torque_sensor.h"
#include "hardware/world/sensor_to_hand_mapping.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::hardware::world {

/// The robot's force/torque sensor (ATI Net F/T) at a planar arm's hand, as a block with the force
/// port of the simulated arm world (diagrams/arm_world.h, arm_ports), issue 17:
///
///                 ┌──────────────────────┐──▶ interaction_force double [N]  f, the paper's sign
///   joint_state ─▶│ HandForceSensorBlock │──▶ hand_force        Vector2d [N] F in the base frame
///                 │    (Net F/T, RDT)    │──▶ sensor_age        double [s]   age of the record
///                 └──────────────────────┘──▶ sensor_status     double       its status word
///                                         ──▶ contact_force     double [N]   |F|, tared
///
/// Discrete at the controller's period, offset 0. Its update reads joint_state (q1, q2 of THIS
/// tick, latched by the joint block, which reads no input and so updates first) and the reading
/// the rig's JointTorqueSensor took at the start of the tick (the newest RDT record less the
/// tare, in the sensor's frame), and turns the in-plane force into the base frame through the
/// sensor's mounting at the hand (SensorToHandMapping: F_base = R(q1 + q2 + mounting) F_sensor)
/// and f = sign · F_base,x. State: none. Cache (6): [f, F_base (2), age, status, |F|].
/// Structural parameters: the sensor (must outlive the block), the mapping (Problems() empty),
/// the period > 0 [s].
class HandForceSensorBlock final : public systems::LeafSystem {
 public:
  HandForceSensorBlock(std::string name, const JointTorqueSensor& sensor,
                       const SensorToHandMapping& mapping, double period);

  const systems::InputPort<Eigen::Vector4d>& get_joint_state_input() const { return q_; }
  const systems::OutputPort<double>& get_interaction_force_output() const { return f_; }
  const systems::OutputPort<Eigen::Vector2d>& get_hand_force_output() const { return hand_; }
  const systems::OutputPort<double>& get_sensor_age_output() const { return age_; }
  const systems::OutputPort<double>& get_sensor_status_output() const { return status_; }
  const systems::OutputPort<double>& get_contact_force_output() const { return force_; }

 private:
  void Latch(const systems::Context& c, std::span<double> state) const;

  const JointTorqueSensor& sensor_;
  SensorToHandMapping mapping_;
  systems::InputPort<Eigen::Vector4d> q_;
  systems::OutputPort<double> f_, age_, status_, force_;
  systems::OutputPort<Eigen::Vector2d> hand_;
};

}  // namespace forcesync::hardware::world
