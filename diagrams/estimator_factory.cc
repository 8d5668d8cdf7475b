#include "diagrams/estimator_factory.h"

#include "control/adaptive_estimator.h"
#include "systems/framework/diagram_builder.h"

namespace forcesync::diagrams {
namespace {

template <class Estimator>
EstimatorPorts PortsOf(const Estimator& e) {
  EstimatorPorts ports;
  ports.force = &e.get_force_input();
  ports.x = &e.get_x_input();
  ports.xdot = &e.get_xdot_input();
  ports.estimate = &e.get_estimate_output();
  return ports;
}

}  // namespace

EstimatorFactory AdaptiveLaw(const EstimatorSettings& settings) {
  return [settings](systems::DiagramBuilder& b, const control::IntentionEstimate& initial,
                    double period) {
    return PortsOf(*b.AddSystem<control::AdaptiveEstimator>("estimator", settings.gamma, initial,
                                                            period, settings.law));
  };
}

EstimatorFactory LearningLaw(const EstimatorSettings& settings) {
  return [settings](systems::DiagramBuilder& b, const control::IntentionEstimate& initial,
                    double period) {
    auto* e = b.AddSystem<control::LearningEstimator>("estimator", settings.gamma,
                                                      settings.learning_period, initial,
                                                      settings.learning_seed, period, settings.law);
    EstimatorPorts ports = PortsOf(*e);
    ports.filtered_force = &e->get_filtered_force_input();
    return ports;
  };
}

EstimatorFactory RbfNetworkLaw(const EstimatorSettings& settings) {
  return [settings](systems::DiagramBuilder& b, const control::IntentionEstimate& initial,
                    double period) {
    return PortsOf(*b.AddSystem<control::RbfEstimator>(
        "estimator", settings.gamma, settings.network, initial, period, settings.law));
  };
}

}  // namespace forcesync::diagrams
