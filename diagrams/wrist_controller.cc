#include "diagrams/wrist_controller.h"

#include "control/joint_computed_torque_current.h"
#include "control/joint_measurement_sampler.h"
#include "control/joint_velocity_setpoint.h"
#include "control/reference_shaper.h"
#include "diagrams/outer_loop.h"
#include "systems/framework/diagram_builder.h"

namespace forcesync::diagrams {

std::unique_ptr<systems::Diagram> BuildWristController(const WristConfig& config) {
  config.Validate();
  const double dt = config.loop.controller_period;
  const double start = config.StartPosition();
  systems::DiagramBuilder b("controller");
  auto* sensor = b.AddSystem<control::JointMeasurementSampler>("sensor", dt);
  b.ExportInput(sensor->get_external_torque_input(), joint_ports::kExternalTorque);
  b.ExportInput(sensor->get_angle_input(), joint_ports::kAngle);
  b.ExportInput(sensor->get_angular_velocity_input(), joint_ports::kAngularVelocity);

  const OuterLoopPorts law =
      AddOuterLoop(b, OuterLoopSettingsOf(config), sensor->get_force_output(),
                   sensor->get_x_output(), sensor->get_xdot_output());
  ExportOuterLoopOutputs(b, law, sensor->get_force_output(), sensor->get_x_output(),
                         sensor->get_xdot_output());

  auto* shaper =
      b.AddSystem<control::ReferenceShaper<1>>("shaper", config.loop.shaper_omega, start, dt);
  b.Connect(law.x_d, shaper->get_input());
  b.ExportOutput(shaper->get_position_output(), "theta_r");
  switch (config.drive_mode) {
    case hardware::epos2::Epos2Mode::kPosition:
      b.ExportOutput(shaper->get_position_output(), joint_ports::kDriveSetpoint);
      break;
    case hardware::epos2::Epos2Mode::kVelocity: {
      auto* setpoint =
          b.AddSystem<control::JointVelocitySetpoint>("setpoint", config.velocity_position_gain);
      b.Connect(shaper->get_position_output(), setpoint->get_position_reference_input());
      b.Connect(shaper->get_velocity_output(), setpoint->get_velocity_reference_input());
      b.Connect(sensor->get_x_output(), setpoint->get_angle_input());
      b.ExportOutput(setpoint->get_setpoint_output(), joint_ports::kDriveSetpoint);
      break;
    }
    case hardware::epos2::Epos2Mode::kCurrent: {
      auto* setpoint =
          b.AddSystem<control::JointComputedTorqueCurrent>("setpoint", config.computed_torque);
      b.Connect(shaper->get_position_output(), setpoint->get_position_reference_input());
      b.Connect(shaper->get_velocity_output(), setpoint->get_velocity_reference_input());
      b.Connect(shaper->get_acceleration_output(), setpoint->get_acceleration_reference_input());
      b.Connect(sensor->get_x_output(), setpoint->get_angle_input());
      b.Connect(sensor->get_xdot_output(), setpoint->get_angular_velocity_input());
      b.Connect(sensor->get_force_output(), setpoint->get_external_torque_input());
      b.ExportOutput(setpoint->get_setpoint_output(), joint_ports::kDriveSetpoint);
      break;
    }
    case hardware::epos2::Epos2Mode::kProfilePosition:  // refused by WristConfig::Validate
      throw std::invalid_argument(
          "drive.mode = profile-position: not a mode the controller "
          "commands; allowed: position | velocity | current");
  }
  return b.Build();
}

}  // namespace forcesync::diagrams
