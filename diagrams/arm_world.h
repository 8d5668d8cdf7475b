#pragma once

#include <memory>

#include "diagrams/arm_config.h"
#include "systems/framework/diagram.h"

namespace forcesync::diagrams {

/// The simulated world of the paper's arm (Section 5.1), on the other side of the arm
/// controller's boundary (arm_ports): the two-link arm, the human limb pushing its tip towards the
/// intention x_h(t), and the force sensor:
///
///   joint_torque ─▶ TwoLinkArmPlant "arm" ─X, Ẋ─┬─▶ HumanLimb (13) "human" ─f─▶ sensor model ─▶
///   interaction_force
///                     ▲        │                │        ▲ x_h                 ("force_sensor",
///                     └── −f ──┼── (tip force)  │   intention "intention"       "sensor_delay")
///                              └─▶ tip_position, tip_velocity, joint_state
///
/// Input: joint_torque Vector2d [N m]. Outputs: interaction_force double [N] (what the sensor
/// measures, the paper's sign), tip_position Vector2d [m], tip_velocity Vector2d [m/s],
/// joint_state Vector4d; for loggers and monitors: true_force double [N] (the limb's f), intention
/// double [m] (x_h). The sensor model (bias, seeded noise, delay; config.sensor) is only inserted
/// when one of them is set: by default interaction_force is the true force (the paper's ideal
/// sensor, sampled by the controller). With human.adaptation_rate > 0 the intention adapts towards
/// the tip's x (AddAdaptingHuman).
std::unique_ptr<systems::Diagram> BuildArmWorld(const ArmConfig& config);

}  // namespace forcesync::diagrams
