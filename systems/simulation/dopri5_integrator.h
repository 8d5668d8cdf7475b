#pragma once

#include <memory>

#include "systems/simulation/integrator.h"

namespace forcesync::systems {

/// Dormand–Prince 5(4) (Boost.Odeint `runge_kutta_dopri5` inside `controlled_runge_kutta`)
/// behind the one-step Integrator interface: an explicit, error-controlled method for non-stiff
/// problems, six right-hand-side evaluations per attempted step (first-same-as-last), with
/// Dormand–Prince's 4th-order dense output.
///
/// Settings used:
/// - rtol in (0, 1), atol > 0 or atol_vector (size n, entries > 0): a step is accepted when
///   max_i |err_i| / (atol_i + rtol |x_i|) <= 1, x taken at the start of the step (odeint's own
///   error norm, with per-component atol). A NaN or Inf in the error estimate rejects the step.
/// - max_step (> 0, infinity = no limit): no step is longer.
/// - initial_step: the first step after Initialize/Reinitialize; 0 = estimated by Hairer's
///   algorithm (one extra right-hand-side evaluation per (re)start).
/// - max_steps: the most accepted steps a sequence of Step() calls may take towards one t_stop
///   without reaching it; IntegratorError beyond.
/// fixed_step is not used.
///
/// Step(t_stop) takes exactly one accepted step, retrying rejected attempts with odeint's smaller
/// proposals; the step is cut (or stretched by at most 1 %, to avoid a sliver) so that it lands on
/// t_stop, and then time() == t_stop exactly. A step shortened to land on t_stop does not shrink
/// the proposal for the next one. If the proposed step underflows (t + dt == t) or 100 attempts in
/// one call are rejected, Step() throws IntegratorError naming the time.
///
/// Initialize() and Reinitialize() only store (t, x): the first Step() after them evaluates f(t, x)
/// and, for the automatic initial step, one more (so a restart costs 1–2 evaluations).
/// InterpolateState() is odeint's `calc_state` (Dormand–Prince continuous extension, 4th order)
/// over the last accepted step, exact at both ends.
///
/// Initialize() allocates (all odeint buffers are sized there, so no warm-up step is needed);
/// Step(), Reinitialize(), InterpolateState() and stats() do not. An exception from the OdeRhs
/// propagates out of Step() and leaves time() and state() at the last accepted step.
class Dopri5Integrator final : public Integrator {
 public:
  /// Validates the settings (std::invalid_argument).
  explicit Dopri5Integrator(const IntegratorSettings& settings);
  ~Dopri5Integrator() override;
  Dopri5Integrator(const Dopri5Integrator&) = delete;
  Dopri5Integrator& operator=(const Dopri5Integrator&) = delete;

  IntegratorKind kind() const override { return IntegratorKind::kDopri5; }
  void Initialize(int n, double t0, const double* x0, OdeRhs* rhs) override;
  void Reinitialize(double t, const double* x) override;
  double Step(double t_stop) override;
  double time() const override;
  const double* state() const override;
  void InterpolateState(double t, double* x) const override;
  const IntegratorStats& stats() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace forcesync::systems
