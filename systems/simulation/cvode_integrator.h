#pragma once

#include <memory>

#include "systems/simulation/integrator.h"

namespace forcesync::systems {

/// SUNDIALS CVODE (6.4) behind the one-step Integrator interface, for both linear multistep
/// families:
///
/// - kCvodeAdams: Adams–Moulton, orders 1–12, solved by fixed-point (functional) iteration without
///   a Jacobian or linear solver. It is meant for non-stiff problems, where the iteration
///   converges and is cheaper than Newton (no Jacobian, no LU); on a stiff problem it takes tiny
///   steps or fails with a convergence error, and kCvodeBdf is the method to use.
/// - kCvodeBdf: backward differentiation formulas, orders 1–5, solved by Newton iteration with
///   SUNDIALS' dense linear solver and its difference-quotient Jacobian (n extra right-hand-side
///   evaluations per Jacobian, counted in stats().rhs_evaluations).
///
/// Settings used: rtol in (0, 1); atol > 0, or atol_vector (one entry > 0 per state component,
/// size n) for per-component absolute tolerances; max_step (CVodeSetMaxStep; infinity = no
/// limit); initial_step (CVodeSetInitStep; 0 lets CVODE estimate it, which costs a few
/// right-hand-side evaluations after every (re)initialisation); max_steps, the most accepted
/// steps a sequence of Step() calls may take towards one t_stop without reaching it (CVODE's
/// mxstep has no effect in one-step mode, so this class counts). fixed_step is not used.
///
/// Step(t_stop) is CVodeSetStopTime(t_stop) + CVode(CV_ONE_STEP): CVODE shortens the step that
/// would cross t_stop, so a step never passes it, and the state returned at t_stop is exact to
/// round-off. Reinitialize() is CVodeReInit: O(n), no allocation, but the method restarts at
/// order 1 with a small step (and, for BDF, a new Jacobian), which is the price of an event.
/// InterpolateState() is CVodeGetDky on CVODE's Nordsieck history, valid over the last step.
///
/// CVODE's messages are not printed: an error handler keeps the last one, and every failure
/// becomes an IntegratorError naming the method, the time, CVODE's return flag and its message.
/// An exception thrown by the OdeRhs is caught inside the C callback (it must not unwind through
/// CVODE), CVODE is told the failure is unrecoverable, and the exception is rethrown from Step()
/// once CVODE has returned; time() and state() then still hold the last accepted step.
///
/// Right-hand-side values with a NaN or Inf are reported to CVODE as recoverable failures (CVODE
/// alone would accept them): CVODE retries with smaller steps, and if it cannot get past them the
/// IntegratorError says where the NaN appeared. A step that no longer advances t is an error too.
///
/// Allocation: Initialize() allocates (context, vectors, solver memory); Reinitialize(),
/// InterpolateState() and stats() never do, nor does Step(), with one exception: for kCvodeBdf,
/// CVODE allocates its saved Jacobian lazily in the first Step() after Initialize() (once; it is
/// kept across Reinitialize()). Code that counts allocations must take one warm-up step. (CVODE's
/// built-in dense difference-quotient Jacobian allocates on every evaluation, so this class
/// installs its own, the same algorithm on preallocated vectors.) Not thread-safe.
class CvodeIntegrator final : public Integrator {
 public:
  /// `kind` must be kCvodeAdams or kCvodeBdf; the settings are validated. Both throw
  /// std::invalid_argument otherwise.
  CvodeIntegrator(IntegratorKind kind, const IntegratorSettings& settings);
  ~CvodeIntegrator() override;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  IntegratorKind kind() const override;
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
