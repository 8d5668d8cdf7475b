#pragma once

#include "control/intention_estimate.h"
#include "systems/framework/input_port.h"
#include "systems/framework/output_port.h"

namespace forcesync::control {

/// The ports of an intention estimator block, as the outer loop (diagrams::AddOuterLoop) wires
/// them: it connects the sampled f, x, ẋ (and f' when `filtered_force` is set) and feeds
/// `estimate` to RestPosition (15)-(16). Inputs left null are not connected (the block must then
/// not declare them). In joint space (the wrist) f is the external torque [N m], x the angle
/// [rad], ẋ the rate [rad/s].
struct EstimatorPorts {
  const systems::InputPort<double>* force = nullptr;           ///< f [N]
  const systems::InputPort<double>* x = nullptr;               ///< x [m]
  const systems::InputPort<double>* xdot = nullptr;            ///< ẋ [m/s]
  const systems::InputPort<double>* filtered_force = nullptr;  ///< f' [m] (optional)
  const systems::OutputPort<IntentionEstimate>* estimate = nullptr;
};

/// The ports of a block with the estimators' accessors (get_force_input, …).
template <class Estimator>
EstimatorPorts PortsOf(const Estimator& e) {
  EstimatorPorts ports;
  ports.force = &e.get_force_input();
  ports.x = &e.get_x_input();
  ports.xdot = &e.get_xdot_input();
  ports.estimate = &e.get_estimate_output();
  return ports;
}

}  // namespace forcesync::control
