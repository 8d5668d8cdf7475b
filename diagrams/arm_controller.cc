#include "diagrams/arm_controller.h"

#include "control/adaptive_inner_loop.h"
#include "control/integrated_inverse_kinematics.h"
#include "control/inverse_kinematics.h"
#include "control/measurement_sampler.h"
#include "control/reference_shaper.h"
#include "control/two_link_regressor.h"
#include "diagrams/outer_loop.h"
#include "plants/two_link_arm_model.h"
#include "systems/framework/diagram_builder.h"

namespace forcesync::diagrams {

OuterLoopSettings ArmOuterLoopSettings(const ArmConfig& config) {
  const Eigen::Vector2d start =
      plants::TwoLinkArmModel(config.arm.parameters).ForwardKinematics(config.arm.initial_q);
  OuterLoopSettings outer = OuterLoopSettingsOf(config);
  outer.x_start = start.x();
  outer.axis = 0;
  outer.other_axis_value = start.y();
  return outer;
}

std::unique_ptr<systems::Diagram> BuildArmController(const ArmConfig& config) {
  config.Validate();
  const double dt = config.loop.controller_period;
  systems::DiagramBuilder b("controller");
  auto* sensor = b.AddSystem<control::MeasurementSampler>("sensor", 0, dt);
  b.ExportInput(sensor->get_force_input(), arm_ports::kInteractionForce);
  b.ExportInput(sensor->get_tip_position_input(), arm_ports::kTipPosition);
  b.ExportInput(sensor->get_tip_velocity_input(), arm_ports::kTipVelocity);
  b.ExportInput(sensor->get_joint_state_input(), arm_ports::kJointState);

  // The controller's own model of the robot: the start tip position from the start pose.
  const plants::TwoLinkArmModel model(config.arm.parameters);
  const Eigen::Vector2d start = model.ForwardKinematics(config.arm.initial_q);
  const OuterLoopPorts law =
      AddOuterLoop(b, ArmOuterLoopSettings(config), sensor->get_force_output(),
                   sensor->get_x_output(), sensor->get_xdot_output());
  ExportOuterLoopOutputs(b, law, sensor->get_force_output(), sensor->get_x_output(),
                         sensor->get_xdot_output());

  auto* shaper =
      b.AddSystem<control::ReferenceShaper<2>>("shaper", config.loop.shaper_omega, start, dt);
  b.Connect(law.X_d, shaper->get_input());
  const control::TwoLinkGeometry geometry{config.arm.parameters.l1, config.arm.parameters.l2};
  systems::OutputPort<Eigen::Vector2d> q_d, qdot_d, qddot_d;
  if (config.ik_kind == InverseKinematicsKind::kClosedForm) {
    control::InverseKinematicsOptions options;
    options.period = dt;
    auto* ik = b.AddSystem<control::InverseKinematics>("ik", geometry, options);
    b.Connect(shaper->get_position_output(), ik->get_position_input());
    b.Connect(shaper->get_velocity_output(), ik->get_velocity_input());
    b.Connect(shaper->get_acceleration_output(), ik->get_acceleration_input());
    q_d = ik->get_q_output();
    qdot_d = ik->get_qdot_output();
    qddot_d = ik->get_qddot_output();
  } else {
    control::IntegratedInverseKinematicsOptions options;
    options.period = dt;
    auto* ik = b.AddSystem<control::IntegratedInverseKinematics>("ik", geometry,
                                                                 config.arm.initial_q, options);
    b.Connect(shaper->get_velocity_output(), ik->get_velocity_input());
    b.Connect(shaper->get_acceleration_output(), ik->get_acceleration_input());
    b.Connect(sensor->get_q_output(), ik->get_q_input());
    b.Connect(sensor->get_qdot_output(), ik->get_qdot_input());
    q_d = ik->get_q_output();
    qdot_d = ik->get_qdot_output();
    qddot_d = ik->get_qddot_output();
  }
  control::AdaptiveInnerLoopOptions inner;
  inner.alpha = config.alpha;
  inner.K = config.K;
  inner.Gamma = config.Gamma;
  inner.period = dt;
  inner.sigma = config.inner_sigma;  // σ-modification / projection of (7), off by default
  inner.upsilon_max = config.inner_upsilon_max;
  auto* inner_loop = b.AddSystem<control::AdaptiveInnerLoop>(
      "inner_loop", std::make_shared<control::TwoLinkRegressor>(), geometry, inner);
  b.Connect(q_d, inner_loop->get_q_desired_input());
  b.Connect(qdot_d, inner_loop->get_qdot_desired_input());
  b.Connect(qddot_d, inner_loop->get_qddot_desired_input());
  b.Connect(sensor->get_q_output(), inner_loop->get_q_input());
  b.Connect(sensor->get_qdot_output(), inner_loop->get_qdot_input());
  b.Connect(sensor->get_force_vector_output(), inner_loop->get_force_input());
  b.ExportOutput(inner_loop->get_torque_output(), arm_ports::kJointTorque);
  b.ExportOutput(inner_loop->get_parameter_estimate_output(), "upsilon_hat");
  b.ExportOutput(inner_loop->get_error_output(), "joint_error");
  b.ExportOutput(q_d, "q_d");
  return b.Build();
}

}  // namespace forcesync::diagrams
