#include "diagrams/arm_world.h"

#include "diagrams/adapting_human.h"
#include "diagrams/arm_controller.h"
#include "diagrams/force_sensor_chain.h"
#include "diagrams/intention_source.h"
#include "plants/human_limb.h"
#include "plants/two_link_arm_plant.h"
#include "systems/framework/diagram_builder.h"

namespace forcesync::diagrams {

std::unique_ptr<systems::Diagram> BuildArmWorld(const ArmConfig& config) {
  config.Validate();
  systems::DiagramBuilder b("world");
  auto* arm = b.AddSystem<plants::TwoLinkArmPlant>("arm", config.arm);
  plants::HumanLimbParameters limb;
  limb.c_h = config.loop.human.c_h;
  limb.k_h = config.loop.human.k_h;
  limb.k1 = config.loop.human.k1;
  limb.k2 = config.loop.human.k2;
  auto* human = b.AddSystem<plants::HumanLimb>("human", limb);
  // The scenario's intention, or a human who adapts it towards the robot (human.adaptation_rate).
  const systems::OutputPort<double> intention = AddAdaptingHuman(
      b, config.loop.human.adaptation_rate, AddIntentionSource(b, config.Intention()),
      ScalarSignal::Of(arm->get_tip_position_output(), 0));
  b.Connect(intention, human->get_intention_input());
  b.Connect(arm->get_tip_position_output(), human->get_tip_position_input());
  b.Connect(arm->get_tip_velocity_output(), human->get_tip_velocity_input());
  b.Connect(human->get_force_on_robot_output(), arm->get_tip_force_input());
  b.ExportInput(arm->get_joint_torque_input(), arm_ports::kJointTorque);

  b.ExportOutput(AddSensorModel(b, config.loop.sensor, config.loop.controller_period,
                                human->get_force_output()),
                 arm_ports::kInteractionForce);
  b.ExportOutput(arm->get_tip_position_output(), arm_ports::kTipPosition);
  b.ExportOutput(arm->get_tip_velocity_output(), arm_ports::kTipVelocity);
  b.ExportOutput(arm->get_joint_state_output(), arm_ports::kJointState);
  b.ExportOutput(human->get_force_output(), "true_force");
  b.ExportOutput(intention, "intention");
  return b.Build();
}

}  // namespace forcesync::diagrams
