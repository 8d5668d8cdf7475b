#include "diagrams/wrist_world.h"

#include "diagrams/adapting_human.h"
#include "diagrams/command_latency_file.h"
#include "diagrams/force_sensor_chain.h"
#include "diagrams/intention_source.h"
#include "diagrams/wrist_controller.h"
#include "plants/epos2_current_regulator.h"
#include "plants/epos2_motion_regulator.h"
#include "plants/geared_motor.h"
#include "plants/joint_human_limb.h"
#include "plants/single_joint_plant.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/command_latency.h"
#include "systems/primitives/delay_line.h"

namespace forcesync::diagrams {

namespace {

// The one wiring of the world; `demand_kind_input` adds the regulator's run-time kind input.
std::unique_ptr<systems::Diagram> BuildWorld(const WristConfig& config, bool demand_kind_input) {
  config.Validate();
  systems::DiagramBuilder b("world");
  plants::Epos2MotionRegulatorSettings motion = config.motion_regulator;
  motion.mode = config.drive_mode;
  motion.demand_kind_input = demand_kind_input;
  auto* regulator = b.AddSystem<plants::Epos2MotionRegulator>("motion_regulator", motion);
  auto* current =
      b.AddSystem<plants::Epos2CurrentRegulator>("current_regulator", config.current_regulator);
  auto* motor = b.AddSystem<plants::GearedMotor>("motor", config.motor);
  auto* joint = b.AddSystem<plants::SingleJointPlant>(
      "joint", config.TotalJointInertia(), config.joint_friction, config.StartPosition());
  plants::JointHumanLimbParameters limb;
  limb.c_h = config.loop.human.c_h;
  limb.k_h = config.loop.human.k_h;
  limb.k1 = config.loop.human.k1;
  limb.k2 = config.loop.human.k2;
  auto* human = b.AddSystem<plants::JointHumanLimb>("human", limb);
  // The scenario's intention, or a human who adapts it towards the joint (human.adaptation_rate).
  const systems::OutputPort<double> intention = AddAdaptingHuman(
      b, config.loop.human.adaptation_rate, AddIntentionSource(b, config.Intention()),
      ScalarSignal::Of(joint->get_angle_output()));

  // The robot's timing (timing.*): the command taken L_k after each tick, at the current cycle.
  const WristConfig::Timing& timing = config.timing;
  if (timing.VaryingLatency()) {
    const double T = config.loop.controller_period, h = config.current_regulator.period;
    const double start =
        config.drive_mode == hardware::epos2::Epos2Mode::kPosition ? config.StartPosition() : 0.0;
    auto* latency =
        timing.from.empty()
            ? b.AddSystem<primitives::CommandLatency>("command_latency", T, h,
                                                      config.motion_regulator.offset, timing.jitter,
                                                      timing.seed, start)
            : b.AddSystem<primitives::CommandLatency>(
                  "command_latency", T, h, ReadCommandLatencies("timing.from", timing.from), start);
    b.ExportInput(latency->get_input(), joint_ports::kDriveSetpoint);
    b.Connect(latency->get_output(), regulator->get_setpoint_input());
  } else {
    b.ExportInput(regulator->get_setpoint_input(), joint_ports::kDriveSetpoint);
  }
  if (demand_kind_input) b.ExportInput(regulator->get_demand_kind_input(), kDriveDemandKind);
  b.Connect(joint->get_angle_output(), regulator->get_angle_input());
  b.Connect(joint->get_angular_velocity_output(), regulator->get_angular_velocity_input());
  b.Connect(regulator->get_current_demand_output(), current->get_current_demand_input());
  b.Connect(motor->get_current_output(), current->get_current_input());
  b.Connect(current->get_voltage_output(), motor->get_voltage_input());
  b.Connect(joint->get_angular_velocity_output(), motor->get_angular_velocity_input());
  b.Connect(motor->get_joint_torque_output(), joint->get_motor_torque_input());
  b.Connect(human->get_torque_on_joint_output(), joint->get_external_torque_input());
  b.Connect(intention, human->get_intention_input());
  b.Connect(joint->get_angle_output(), human->get_angle_input());
  b.Connect(joint->get_angular_velocity_output(), human->get_angular_velocity_input());

  b.ExportOutput(AddSensorModel(b, config.loop.sensor, config.loop.controller_period,
                                human->get_torque_output()),
                 joint_ports::kExternalTorque);
  if (timing.angle_delay > 0) {  // what the controller gets is that many ticks old
    const double T = config.loop.controller_period;
    auto* angle = b.AddSystem<primitives::DelayLine<double>>("angle_delay", T, timing.angle_delay,
                                                             config.StartPosition());
    auto* rate =
        b.AddSystem<primitives::DelayLine<double>>("velocity_delay", T, timing.angle_delay, 0.0);
    b.Connect(joint->get_angle_output(), angle->get_input());
    b.Connect(joint->get_angular_velocity_output(), rate->get_input());
    b.ExportOutput(angle->get_output(), joint_ports::kAngle);
    b.ExportOutput(rate->get_output(), joint_ports::kAngularVelocity);
  } else {
    b.ExportOutput(joint->get_angle_output(), joint_ports::kAngle);
    b.ExportOutput(joint->get_angular_velocity_output(), joint_ports::kAngularVelocity);
  }
  b.ExportOutput(human->get_torque_output(), "true_torque");
  b.ExportOutput(intention, "intention");
  b.ExportOutput(motor->get_current_output(), "motor_current");
  b.ExportOutput(current->get_voltage_output(), "motor_voltage");
  b.ExportOutput(regulator->get_current_demand_output(), "current_demand");
  return b.Build();
}

}  // namespace

std::unique_ptr<systems::Diagram> BuildWristWorld(const WristConfig& config) {
  return BuildWorld(config, false);
}

std::unique_ptr<systems::Diagram> BuildWristWorldWithDemandKind(const WristConfig& config) {
  return BuildWorld(config, true);
}

}  // namespace forcesync::diagrams
