#include "diagrams/wrist_controller.h"

#include "diagrams/outer_loop.h"
#include "control/joint_computed_torque_current.h"
#include "control/joint_measurement_sampler.h"
#include "control/joint_velocity_setpoint.h"
#include "control/reference_shaper.h"
#include "systems/framework/diagram_builder.h"

namespace forcesync::diagrams {

EstimatorFactory WristEstimatorOf(const WristLoopConfig& config) {
  if (config.estimator_factory) return config.estimator_factory;
  EstimatorSettings s;
  s.gamma = config.Gamma();
  s.learning_period = config.EffectiveLearningPeriod();
  s.learning_seed = config.learning_seed;
  s.network = config.EffectiveNetwork();
  switch (config.controller) {
    case Controller::kImpedance:
      return {};
    case Controller::kAdaptive:
      return AdaptiveLaw(s);
    case Controller::kLearning:
      return LearningLaw(s);
    case Controller::kNn:
      return RbfNetworkLaw(s);
  }
  return {};
}

std::unique_ptr<systems::Diagram> BuildWristController(const WristLoopConfig& config) {
  config.Validate();
  const double dt = config.controller_period;
  const double start = config.StartAngle();
  systems::DiagramBuilder b("controller");
  auto* sensor = b.AddSystem<control::JointMeasurementSampler>("sensor", dt);
  b.ExportInput(sensor->get_external_torque_input(), joint_ports::kExternalTorque);
  b.ExportInput(sensor->get_angle_input(), joint_ports::kAngle);
  b.ExportInput(sensor->get_angular_velocity_input(), joint_ports::kAngularVelocity);

  OuterLoopSettings outer;
  outer.m_d = config.m_d;
  outer.c_d = config.c_d;
  outer.g_d = config.g_d;
  outer.period = dt;
  outer.x_start = start;
  outer.estimator = WristEstimatorOf(config);
  const OuterLoopPorts law = AddOuterLoop(b, outer, sensor->get_force_output(),
                                          sensor->get_x_output(), sensor->get_xdot_output());
  b.ExportOutput(law.f_filtered, "f_filtered");
  b.ExportOutput(law.x0, "x0");
  b.ExportOutput(law.x_d, "x_d");
  if (law.estimate.valid()) b.ExportOutput(law.estimate, "estimate");

  auto* shaper = b.AddSystem<control::ReferenceShaper<1>>("shaper", config.shaper_omega, start, dt);
  b.Connect(law.x_d, shaper->get_input());
  b.ExportOutput(shaper->get_position_output(), "theta_r");
  switch (config.drive_mode) {
    case plants::Epos2OperatingMode::kPosition:
      b.ExportOutput(shaper->get_position_output(), joint_ports::kDriveSetpoint);
      break;
    case plants::Epos2OperatingMode::kVelocity: {
      auto* setpoint =
          b.AddSystem<control::JointVelocitySetpoint>("setpoint", config.velocity_position_gain);
      b.Connect(shaper->get_position_output(), setpoint->get_position_reference_input());
      b.Connect(shaper->get_velocity_output(), setpoint->get_velocity_reference_input());
      b.Connect(sensor->get_x_output(), setpoint->get_angle_input());
      b.ExportOutput(setpoint->get_setpoint_output(), joint_ports::kDriveSetpoint);
      break;
    }
    case plants::Epos2OperatingMode::kCurrent: {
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
  }
  return b.Build();
}

}  // namespace forcesync::diagrams
