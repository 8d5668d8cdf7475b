// The paper's point-to-point case (Section 5.1, Figs. 4-8) built by hand from the blocks, without
// a rig's loop builder (rigs/arm_rig.h): a human limb pulls a two-link Simbody arm towards
// x_h = 0.25 m; the adaptive law (18) moves the impedance model's rest position so that the force
// goes to zero.
//
//   ./build/examples/point_to_point_by_hand [out.csv]
//
// Every number is the paper's (or docs/controller_recipe.md's where the paper gives none).

#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>

#include "control/adaptive_estimator.h"
#include "control/adaptive_inner_loop.h"
#include "control/impedance_filter.h"
#include "control/inverse_kinematics.h"
#include "control/measurement_sampler.h"
#include "control/reference_shaper.h"
#include "control/rest_position.h"
#include "control/two_link_regressor.h"
#include "plants/human_limb.h"
#include "plants/two_link_arm_plant.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant_source.h"
#include "systems/simulation/simulator.h"

using namespace forcesync;

int main(int argc, char** argv) {
  const double dt = 1e-3;  // every controller block runs at 1 kHz
  systems::DiagramBuilder b("point_to_point");

  // The human: intention x_h = 0.25 m, limb f = ẋ + 50 (x − x_h) + δ(x, ẋ) (13).
  auto* intention = b.AddSystem<primitives::ConstantSource<double>>("intention", 0.25);
  auto* human = b.AddSystem<plants::HumanLimb>("human");  // c_h = 1, k_h = 50, k1 = 0.4, k2 = 0.1

  // The arm (3), Simbody, starting at q = (−π/3, 2π/3): tip at (0.2, 0) m.
  auto* arm = b.AddSystem<plants::TwoLinkArmPlant>("arm");
  b.Connect(intention->get_output(), human->get_intention_input());
  b.Connect(arm->get_tip_position_output(), human->get_tip_position_input());
  b.Connect(arm->get_tip_velocity_output(), human->get_tip_velocity_input());
  b.Connect(human->get_force_on_robot_output(), arm->get_tip_force_input());  // pushes with −f

  // The controller samples f, x, ẋ, q, q̇ once per tick.
  auto* sensor = b.AddSystem<control::MeasurementSampler>("sensor", /*axis=*/0, dt);
  b.Connect(human->get_force_output(), sensor->get_force_input());
  b.Connect(arm->get_tip_position_output(), sensor->get_tip_position_input());
  b.Connect(arm->get_tip_velocity_output(), sensor->get_tip_velocity_input());
  b.Connect(arm->get_joint_state_output(), sensor->get_joint_state_input());

  // Impedance model (12): m_d f'' + c_d f' = f, and the rest position (15)-(16) from the
  // adaptive estimates (18), γ = 0.01, x̂_h(0) = start position.
  auto* filter = b.AddSystem<control::ImpedanceFilter<1>>("impedance_filter", 1.5, 150.0, 0.0, dt);
  auto* estimator = b.AddSystem<control::AdaptiveEstimator>(
      "estimator", 0.01, control::IntentionEstimate{0.2, 0.0, 0.0, 0.0}, dt);
  auto* rest = b.AddSystem<control::RestPosition>("rest_position");
  b.Connect(sensor->get_force_output(), filter->get_input());
  b.Connect(sensor->get_force_output(), estimator->get_force_input());
  b.Connect(sensor->get_x_output(), estimator->get_x_input());
  b.Connect(sensor->get_xdot_output(), estimator->get_xdot_input());
  b.Connect(filter->get_output(), rest->get_filtered_force_input());
  b.Connect(estimator->get_estimate_output(), rest->get_estimate_input());
  b.Connect(sensor->get_force_output(), rest->get_force_input());
  b.Connect(sensor->get_x_output(), rest->get_x_input());
  b.Connect(sensor->get_xdot_output(), rest->get_xdot_input());

  // x_d (y_d = 0) → smooth reference (ω_n = 25 rad/s) → inverse kinematics → inner loop (6)-(8).
  auto* shaper =
      b.AddSystem<control::ReferenceShaper<2>>("shaper", 25.0, Eigen::Vector2d(0.2, 0), dt);
  control::InverseKinematicsOptions ik_options;
  ik_options.period = dt;
  auto* ik =
      b.AddSystem<control::InverseKinematics>("ik", control::TwoLinkGeometry{0.2, 0.2}, ik_options);
  control::AdaptiveInnerLoopOptions inner_options;  // α = 1, K = diag(5, 7.5), Γ = 0.5 I
  inner_options.period = dt;
  auto* inner = b.AddSystem<control::AdaptiveInnerLoop>(
      "inner_loop", std::make_shared<control::TwoLinkRegressor>(),
      control::TwoLinkGeometry{0.2, 0.2}, inner_options);
  b.Connect(rest->get_planar_command_output(), shaper->get_input());
  b.Connect(shaper->get_position_output(), ik->get_position_input());
  b.Connect(shaper->get_velocity_output(), ik->get_velocity_input());
  b.Connect(shaper->get_acceleration_output(), ik->get_acceleration_input());
  b.Connect(ik->get_q_output(), inner->get_q_desired_input());
  b.Connect(ik->get_qdot_output(), inner->get_qdot_desired_input());
  b.Connect(ik->get_qddot_output(), inner->get_qddot_desired_input());
  b.Connect(sensor->get_q_output(), inner->get_q_input());
  b.Connect(sensor->get_qdot_output(), inner->get_qdot_input());
  b.Connect(sensor->get_force_vector_output(), inner->get_force_input());
  b.Connect(inner->get_torque_output(), arm->get_joint_torque_input());
  auto diagram = b.Build();

  // Simulate 15 s with CVODE (Adams), logging every 10 ms.
  systems::SimulatorConfig config;
  config.integrator = systems::IntegratorKind::kCvodeAdams;
  config.settings.rtol = 1e-6;
  config.settings.atol = 1e-8;
  systems::Simulator simulator(*diagram, config);
  systems::Logger log(0.01);
  log.AddPort(arm->get_tip_position_output(), "", {"x", "y"});
  log.AddPort(human->get_force_output(), "f");
  log.AddPort(estimator->get_estimate_output(), "", {"xh_hat", "ch_hat", "k1_hat", "k2_hat"});
  log.AddPort(inner->get_error_output(), "", {"e1", "e2"});
  simulator.AddLogger(&log);
  const systems::SimulationStatus status = simulator.AdvanceTo(15.0);
  if (!status.ok()) std::cerr << status.message << '\n';

  const int f = log.ColumnIndex("f");
  std::printf("f(0) = %.4f N, f(15 s) = %.6f N, x(15 s) = %.5f m, x_h estimate %.5f m\n",
              log.at(0, f), log.at(log.num_rows() - 1, f),
              log.at(log.num_rows() - 1, log.ColumnIndex("x")),
              log.at(log.num_rows() - 1, log.ColumnIndex("xh_hat")));
  std::printf("%ld steps, %ld right-hand sides, %ld controller ticks, %.3f s wall\n",
              simulator.stats().steps, simulator.stats().rhs_evaluations, simulator.stats().events,
              simulator.stats().wall_time);
  if (argc > 1) log.WriteCsv(argv[1]);
  return status.ok() ? 0 : 1;
}
