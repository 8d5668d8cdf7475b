#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/dissipation_check.h"
#include "analysis/moving_window_sum.h"
#include "analysis/port_reader.h"
#include "control/intention_estimate.h"
#include "diagrams/closed_loop.h"
#include "diagrams/monitor_settings.h"
#include "diagrams/stability_report.h"
#include "systems/framework/diagram.h"
#include "systems/simulation/integrator.h"
#include "systems/simulation/monitor.h"

namespace forcesync::systems {
class Simulator;
}

namespace forcesync::analysis {
class LeastSquaresAccumulator;
}

namespace forcesync::control {
class LearningEstimator;
class RbfEstimator;
}  // namespace forcesync::control

namespace forcesync::diagrams {

class RigConfig;
struct ClosedLoop;

/// Every statement of docs/equations.md §5 watched along a run, from the estimator's state and the
/// true human parameters of the config (known in simulation), on any rig: in its interaction space
/// (the arm's x [m] and f [N]; a joint's θ [rad] and τ [N m]; docs/stability_analysis.md,
/// "Lyapunov monitors", and "The wrist in joint space"). The theorem the law of config.loop.law is
/// registered with (control::LyapunovTheorem) chooses the function:
///
///   adaptive (18): Theorem 1, V1 = |θ̂ − θ|²/(2γ), θ = [x_h, c_h/k_h, ±k1/k_h, ±k2/k_h], (28) with
///                  c = 1/k_h;
///   learning (20): Theorem 2, V2 = U + W, U = |ξ̂ − ξ|²/(2γ), ξ = [c_h/k_h, ±k1/k_h, ±k2/k_h],
///                  W = (dt/2λ) Σ over the last T/dt ticks of (x̂_h − x_h)² with x̂_h as the law
///                  remembers it (the estimator's memory), from 0 while t < T; (36) with
///                  c = 1/k_h + λ/2 (λ = γ) on the intervals from t = T;
///   nn (21):       Theorem 3, V3 = (|ŵ − w*|² + |ξ̂ − ξ|²)/(2γ), w* the least-squares fit of x_h
///                  over the run's basis values (a first pass of the same run, in AttachTo), (40)
///                  with c = 1/k_h; the fit's residual is the approximation error ε must dominate.
///
/// Each under the paper's reading (+k1/k_h, +k2/k_h) and the corrected one (−k1/k_h, −k2/k_h), in
/// plain form (−c ∫f²) and Lemma 2's (−c ∫f² + ∫e f, e = x − x_d the measured tracking error),
/// on every controller tick interval and in integrated form (analysis::DissipationCheck); the L2
/// budget ∫f² ≤ V(0)/c; ∫e², e → 0; every state bounded; f → 0. V is read at the instant after
/// each tick's events, from the held estimate (the pre-update θ̂_k), so that the interval
/// [t_k, t_{k+1}] pairs the update made from the tick-k samples with ∫_{t_k}^{t_{k+1}} f² dt.
///
/// On the robot the world has no intention port (LoopSignals::intention invalid) and the human's
/// true parameters are unknown: f is then the measured torque, and x_h(t) and θ are the model's
/// (the config's intention and human.*, what `simulate` would use), evaluated at the loop's time.
/// The report labels each statement's basis (StabilityReport::measured_basis, model_basis).
/// Theorem 3 is not checked there: its ideal weights need a first pass of the same run.
///
/// Use: construct, AttachTo(simulator) before the run, Report() after it; or, for a loop ticked
/// by hand (the idealised loop, the robot's), Start(), operator() after every tick, Report(). The
/// monitor call allocates nothing; it must outlive the run. One run at a time.
class StabilityMonitors {
 public:
  /// Throws std::invalid_argument if a port the law needs is missing.
  StabilityMonitors(const systems::Diagram& diagram, LoopSignals signals, const RigConfig& config);
  ~StabilityMonitors();
  StabilityMonitors(const StabilityMonitors&) = delete;
  StabilityMonitors& operator=(const StabilityMonitors&) = delete;

  /// For Theorem 3, first runs the same loop from a clone of `simulator`'s context to `t_final`
  /// with a least-squares accumulator (the fit of w*), then adds the monitor to `simulator`.
  void AttachTo(systems::Simulator& simulator, double t_final);
  /// The monitor (after every integrator step and every event).
  systems::MonitorDecision operator()(const systems::Context& context);

  // For a loop driven by hand instead of a Simulator (the idealised loop): Start(), then — if
  // NeedsFirstPass() — a whole run calling FirstPassSample() after every tick and
  // FinishFirstPass(), then the run calling operator() after every tick.
  /// The run goes from t0 to t_final (the tail of "f → 0" is its last quarter).
  void Start(double t0, double t_final);
  /// Theorem 3 needs the ideal weights before the run.
  bool NeedsFirstPass() const;
  /// Adds the tick's basis values and x_h to the fit (call after the events of each tick).
  void FirstPassSample(const systems::Context& context);
  /// Solves the fit (or, without samples, gives Theorem 3 up with the reason in the report).
  void FinishFirstPass();
  /// What was found, after the run.
  StabilityReport Report() const;

  /// The corrected reading's Lemma 2 check as it stands, for a live view of the run: V(t) at the
  /// last tick seen and its bound V(t_0) + ∫ (−c f² + e f) dt, in V's unit (the interaction
  /// space's energy). valid = false before the first tick or for a law without a theorem.
  struct Watch {
    bool valid = false;
    double t = 0.0;
    double v = 0.0;
    double bound = 0.0;
  };
  Watch Current() const;

 private:
  enum class Law { kNone, kAdaptive, kLearning, kNetwork };
  struct Integrals {
    double f2 = 0, ef = 0, abs_ef = 0, e2 = 0;
  };
  void Bind(const systems::Context& context);
  Integrals Sample(const systems::Context& context);
  void Tick(const systems::Context& context, long k);
  double Lyapunov(const systems::Context& context, int reading);
  /// x_h at the context's time: the world's intention port, or on the robot the model's.
  double Intention(const systems::Context& context);
  int BasisValues(const systems::Context& context, double* s);

  const systems::Diagram* diagram_;
  LoopSignals signals_;
  MonitorSettings settings_;
  systems::IntegratorKind integrator_;
  systems::IntegratorSettings integrator_settings_;
  std::string c_h_law_, gamma_reading_;
  bool robust_variants_ = false;
  double learning_period_ = 0.0;
  Law law_ = Law::kNone;
  std::string not_checked_;
  double dt_, gamma_, rate_gamma_ = 0.0, k_h_, t_final_ = 0.0, tail_start_ = 0.0;
  std::array<Eigen::Vector3d, 2> xi_;  ///< [c_h/k_h, ±k1/k_h, ±k2/k_h]: paper, corrected
  double c_ = 0.0;                     ///< dissipation coefficient
  const control::LearningEstimator* learning_ = nullptr;
  const control::RbfEstimator* network_ = nullptr;
  int memory_begin_ = -1;  ///< index of memory[0] in the context's discrete state
  int memory_length_ = 0;
  std::unique_ptr<analysis::MovingWindowSum> window_;
  Eigen::VectorXd ideal_weights_;
  std::unique_ptr<analysis::LeastSquaresAccumulator> fit_accumulator_;
  long fit_last_tick_ = -1;
  StabilityReport::NetworkFit fit_;
  std::vector<double> basis_;  ///< scratch for the basis values (reserved)
  systems::OutputPort<Eigen::VectorXd> weights_port_;

  analysis::PortReader<double> force_, command_, intention_, sf_, sx_, sxd_;
  ScalarSignalReader position_;
  analysis::PortReader<control::IntentionEstimate> estimate_;
  analysis::PortReader<Eigen::VectorXd> weights_;
  // The model's intention (the config's scenario) where the world has none: a diagram of the
  // intention source alone, evaluated at the loop's time.
  std::unique_ptr<systems::Diagram> intention_model_;
  std::unique_ptr<systems::Context> intention_model_context_;
  analysis::PortReader<double> intention_model_reader_;
  bool have_estimate_ = false;
  control::IntentionEstimate estimate_initial_, estimate_final_;

  // [reading][form]: reading 0 = paper, 1 = corrected; form 0 = plain, 1 = Lemma 2.
  std::vector<analysis::DissipationCheck> checks_;
  bool primed_ = false;
  double t_prev_ = 0.0;
  Integrals w_prev_, total_, at_tick_;
  long last_tick_ = -1, ticks_ = 0;
  double tail_f2_ = 0.0, tail_e2_ = 0.0, tail_time_ = 0.0;
  double e_max_ = 0.0;
  double max_abs_state_ = 0.0;
  int max_state_index_ = -1;
  double residual_max_ = 0.0, residual_sq_ = 0.0;
  long residual_n_ = 0;
  bool stopped_ = false;
  std::string stop_reason_;
};

/// The monitors of a rig's loop when config.loop.monitors.lyapunov is set, else null.
std::unique_ptr<StabilityMonitors> MakeStabilityMonitors(const ClosedLoop& loop,
                                                         const RigConfig& config);

}  // namespace forcesync::diagrams
