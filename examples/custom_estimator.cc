// A user's intention law: the adaptive law (18) with σ-modification (leakage towards the start
// position), a textbook robustness fix, written as a block here and registered by name with the
// keys it brings (control::IntentionLawRegistry), so that a config selects it like a built-in
// law: `run.controller=leaky`, `leaky.gamma`, `leaky.sigma` — from --set, a YAML file or a sweep.
// It runs the arm's point-to-point and periodic cases with the paper's law and with this one and
// prints the force metrics side by side.
//
//   ./build/examples/custom_estimator [sigma]        (default σ = 0.05 1/s)
//
// The block follows the controller recipe's convention (docs/controller_recipe.md §3): at each
// tick it outputs the estimate of that tick and then advances it by forward Euler.

#include <cstdio>
#include <cstdlib>
#include <string>

#include "control/intention_estimate.h"
#include "control/intention_law_registry.h"
#include "rigs/builtin_rigs.h"
#include "study/config_loader.h"
#include "study/loop_run.h"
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

/// The law as the registry knows it: its name, its keys (with their defaults and ranges) and how
/// it builds its block from a config.
control::IntentionLaw LeakyAdaptiveLaw() {
  control::IntentionLaw law;
  law.name = "leaky";
  law.help = "the adaptive law (18) with sigma-modification towards the start position";
  // Its V1 is the adaptive law's, but the leak adds −σ θ̃ᵀ(θ̂ − θ̂(0))/γ to V̇1: no theorem is
  // claimed for it (the monitors say so).
  law.keys = {
      control::LawKey::Number("leaky.gamma", "adaptation gain gamma", 0.01, config::Positive()),
      control::LawKey::Number("leaky.sigma", "leak rate sigma [1/s]", 0.05,
                              config::NonNegative("1/s"))};
  law.build = [](systems::DiagramBuilder& b, const control::LawContext& c) {
    auto* e = b.AddSystem<LeakyAdaptiveEstimator>("estimator", c.parameters->Number("leaky.gamma"),
                                                  c.parameters->Number("leaky.sigma"), c.initial,
                                                  c.period);
    return control::PortsOf(*e);
  };
  return law;
}

void Compare(const std::string& scenario, double sigma) {
  const study::RigDefinition& arm = study::RigRegistry::Global().Get("arm");
  auto run = [&](std::vector<std::string> sets) {
    study::ConfigRequest request;
    request.sets = {"run.scenario=" + scenario, "arm.backend=analytic"};  // Simbody: the same
    request.sets.insert(request.sets.end(), sets.begin(), sets.end());
    const study::ResolvedConfig resolved = study::ResolveConfig(arm, request);
    return study::RunLoop(arm, *resolved.config);
  };
  const study::RunResult paper = run({"run.controller=adaptive"});
  const study::RunResult leaky =
      run({"run.controller=leaky", "leaky.sigma=" + std::to_string(sigma)});
  std::printf("%s (%.0f s)\n", scenario.c_str(), paper.config->EffectiveDuration());
  for (const auto* r : {&paper, &leaky}) {
    std::printf("  %-22s RMS |f| %.3f N, final |f| %.5f N, max joint error %.2e rad%s\n",
                r == &paper ? "adaptive law (18)" : "with sigma-modification", r->force.rms,
                r->force.final_abs, r->Metric("max_joint_error"),
                r->status.ok() ? "" : "  (run failed)");
  }
}

int main(int argc, char** argv) {
  const double sigma = argc > 1 ? std::atof(argv[1]) : 0.05;
  rigs::RegisterBuiltInRigs();
  control::IntentionLawRegistry::Global().Register(LeakyAdaptiveLaw());
  std::printf("sigma = %g 1/s\n", sigma);
  Compare("point-to-point", sigma);
  Compare("periodic", sigma);
  return 0;
}
