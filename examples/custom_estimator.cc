// Swapping in a different intention estimator: the adaptive law (18) with σ-modification
// (leakage towards the start position), a textbook robustness fix, written as a block here and
// plugged into the paper's loop through PaperLoopConfig::estimator_factory. It runs the
// point-to-point and periodic cases with the paper's law and with this one and prints the force
// metrics side by side.
//
//   ./build/examples/custom_estimator [sigma]        (default σ = 0.05 1/s)
//
// The block follows the controller recipe's convention (docs/controller_recipe.md §3): at each
// tick it outputs the estimate of that tick and then advances it by forward Euler.

#include <cstdio>
#include <cstdlib>
#include <string>

#include "diagrams/paper_case.h"
#include "control/intention_estimate.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"

using namespace forcesync;

/// dx̂_h/dt = −γ f − σ (x̂_h − x_start); ĉ_h, k̂1, k̂2 by (18). Discrete at period dt.
///
///          ┌─────────────────────────┐
///   f ────▶│                         │
///   x ────▶│ LeakyAdaptiveEstimator  │──▶ estimate   IntentionEstimate (held)
///   xdot ─▶│                         │
///          └─────────────────────────┘
/// Inputs f [N], x [m], xdot [m/s] (sampled). Parameters "gamma" > 0, "sigma" ≥ 0 [1/s].
/// Discrete state (4): the estimate for the next tick (x̂_h, ĉ_h, k̂1, k̂2). Cache (4): the estimate
/// of this tick, which the output holds (the recipe's outputs show the pre-update state).
class LeakyAdaptiveEstimator final : public systems::LeafSystem {
 public:
  LeakyAdaptiveEstimator(std::string name, double gamma, double sigma,
                         const control::IntentionEstimate& initial, double period)
      : LeafSystem(std::move(name)), x_start_(initial.x_h_hat), period_(period) {
    f_ = DeclareInputPort<double>("f");
    x_ = DeclareInputPort<double>("x");
    xdot_ = DeclareInputPort<double>("xdot");
    gamma_ = DeclareNumericParameter("gamma", gamma, 1e-12, 1e12);
    sigma_ = DeclareNumericParameter("sigma", sigma, 0.0, 1e12);
    const Eigen::Vector4d theta(initial.x_h_hat, initial.c_h_hat, initial.k1_hat, initial.k2_hat);
    DeclareDiscreteState(theta, {"x_h_hat", "c_h_hat", "k1_hat", "k2_hat"});
    DeclareCache(theta);
    DeclarePeriodicDiscreteUpdate(period, 0.0, &LeakyAdaptiveEstimator::Update);
    estimate_ = DeclareOutputPort<control::IntentionEstimate>(
        "estimate", &LeakyAdaptiveEstimator::CalcEstimate,
        systems::Feedthrough::None().TimeInvariant());
  }
  const systems::InputPort<double>& get_force_input() const { return f_; }
  const systems::InputPort<double>& get_x_input() const { return x_; }
  const systems::InputPort<double>& get_xdot_input() const { return xdot_; }
  const systems::OutputPort<control::IntentionEstimate>& get_estimate_output() const {
    return estimate_;
  }

 private:
  // Outputs this tick's estimate, then advances it by forward Euler.
  void Update(const systems::Context& c, std::span<double> theta) const {
    std::span<double> held = mutable_cache(c);
    for (int i = 0; i < 4; ++i) held[i] = theta[i];
    const double f = EvalInput(c, f_), x = EvalInput(c, x_), xdot = EvalInput(c, xdot_);
    const double g = period_ * parameter(c, gamma_);
    theta[0] += -g * f - period_ * parameter(c, sigma_) * (theta[0] - x_start_);
    control::StepAuxiliaryEstimates(g, f, x, xdot, &theta[1]);
  }
  void CalcEstimate(const systems::Context& c, control::IntentionEstimate* e) const {
    const auto held = cache(c);
    *e = {held[0], held[1], held[2], held[3]};
  }

  double x_start_, period_;
  systems::InputPort<double> f_, x_, xdot_;
  systems::OutputPort<control::IntentionEstimate> estimate_;
  int gamma_, sigma_;
};

void Compare(diagrams::Scenario scenario, double sigma) {
  diagrams::PaperLoopConfig config;
  config.scenario = scenario;
  config.controller = diagrams::Controller::kAdaptive;
  config.arm.backend = plants::ArmBackend::kClosedForm;  // fast; Simbody gives the same to 1e-9
  const diagrams::PaperCaseResult paper = diagrams::RunPaperCase(config);

  config.estimator_factory = [sigma](systems::DiagramBuilder& b,
                                     const control::IntentionEstimate& initial, double period) {
    auto* e = b.AddSystem<LeakyAdaptiveEstimator>("estimator", 0.01, sigma, initial, period);
    diagrams::EstimatorPorts ports;
    ports.force = &e->get_force_input();
    ports.x = &e->get_x_input();
    ports.xdot = &e->get_xdot_input();
    ports.estimate = &e->get_estimate_output();
    return ports;
  };
  const diagrams::PaperCaseResult leaky = diagrams::RunPaperCase(config);

  std::printf("%s (%.0f s)\n", std::string(diagrams::ToString(scenario)).c_str(),
              config.EffectiveDuration());
  for (const auto* r : {&paper, &leaky}) {
    std::printf("  %-22s RMS |f| %.3f N, final |f| %.5f N, max joint error %.2e rad%s\n",
                r == &paper ? "adaptive law (18)" : "with sigma-modification", r->force.rms,
                r->force.final_abs, r->max_joint_error, r->status.ok() ? "" : "  (run failed)");
  }
}

int main(int argc, char** argv) {
  const double sigma = argc > 1 ? std::atof(argv[1]) : 0.05;
  std::printf("sigma = %g 1/s\n", sigma);
  Compare(diagrams::Scenario::kPointToPoint, sigma);
  Compare(diagrams::Scenario::kPeriodic, sigma);
  return 0;
}
