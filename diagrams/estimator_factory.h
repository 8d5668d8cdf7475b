#pragma once

#include <functional>

#include "control/intention_estimate.h"
#include "control/intention_law_options.h"
#include "control/learning_estimator.h"
#include "control/rbf_estimator.h"
#include "systems/framework/input_port.h"
#include "systems/framework/output_port.h"

namespace forcesync::systems {
class DiagramBuilder;
}  // namespace forcesync::systems

namespace forcesync::diagrams {

/// The ports of an intention estimator, as the outer loop (AddOuterLoop) wires it: it connects the
/// sampled f, x, ẋ (and f' when `filtered_force` is set) and feeds `estimate` to RestPosition
/// (15)-(16). Inputs left null are not connected (the block must then not declare them). In joint
/// space (the wrist) f is the external torque [N m], x the angle [rad], ẋ the rate [rad/s].
struct EstimatorPorts {
  const systems::InputPort<double>* force = nullptr;           ///< f [N]
  const systems::InputPort<double>* x = nullptr;               ///< x [m]
  const systems::InputPort<double>* xdot = nullptr;            ///< ẋ [m/s]
  const systems::InputPort<double>* filtered_force = nullptr;  ///< f' [m] (optional)
  const systems::OutputPort<control::IntentionEstimate>* estimate = nullptr;
};

/// Adds an estimator to `builder` and returns its ports. `initial` holds x̂_h(0) = the start
/// position and ĉ_h = k̂1 = k̂2 = 0; `period` is the controller period [s]. Each built-in law is one
/// (BuiltInEstimator); a user writes their own (examples/custom_estimator.cc).
using EstimatorFactory = std::function<EstimatorPorts(
    systems::DiagramBuilder& builder, const control::IntentionEstimate& initial, double period)>;

/// The settings of the built-in estimators.
struct EstimatorSettings {
  double gamma = 0.01;           ///< γ of (18), (20), (21), > 0
  double learning_period = 4.0;  ///< T of (20) [s], a whole number of controller periods
  control::LearningSeed learning_seed = control::LearningSeed::kImpedance;
  control::RbfNetwork network = control::RbfNetwork::Recipe();  ///< law (21)
  /// The ĉ_h sign and the robust variants of every law (default: the paper's laws).
  control::IntentionLawOptions law;
};

/// The built-in laws of the paper, each as an EstimatorFactory that adds a block named
/// "estimator": the adaptive law (18), the learning law (20), the RBF-network law (21).
EstimatorFactory AdaptiveLaw(const EstimatorSettings& settings);
EstimatorFactory LearningLaw(const EstimatorSettings& settings);
EstimatorFactory RbfNetworkLaw(const EstimatorSettings& settings);

}  // namespace forcesync::diagrams
