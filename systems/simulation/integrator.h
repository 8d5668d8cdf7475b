#pragma once

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace forcesync::systems {

/// The integration methods a Simulator can use, chosen at run time.
enum class IntegratorKind {
  kCvodeAdams,  ///< SUNDIALS CVODE, Adams–Moulton (non-stiff), fixed-point (functional) iteration.
  kCvodeBdf,    ///< SUNDIALS CVODE, BDF (stiff), Newton iteration with the dense linear solver.
  kDopri5,      ///< Boost.Odeint runge_kutta_dopri5, error-controlled, dense output.
  kRk4,         ///< Boost.Odeint classic Runge–Kutta 4, fixed step `fixed_step`.
};

/// Parses "cvode-adams", "cvode-bdf", "dopri5", "rk4"; throws std::invalid_argument naming the
/// allowed values otherwise.
IntegratorKind ParseIntegratorKind(std::string_view name);
/// The inverse of ParseIntegratorKind.
std::string_view IntegratorKindName(IntegratorKind kind);

/// Settings shared by all integrators. Tolerances, max_step, initial_step and max_steps apply to
/// the error-controlled methods (CVODE, dopri5); `fixed_step` to rk4 only.
struct IntegratorSettings {
  double rtol = 1e-6;  ///< relative tolerance, in (0, 1)
  double atol = 1e-8;  ///< absolute tolerance for every component, > 0
  /// Per-component absolute tolerances, each > 0; overrides atol if not empty, and must then have
  /// one entry per state component (checked by Initialize(), std::invalid_argument).
  std::vector<double> atol_vector;
  double max_step = std::numeric_limits<double>::infinity();  ///< largest step [s], > 0
  /// First step after (re)initialisation [s], 0 = automatic; if set, in (0, max_step].
  double initial_step = 0.0;
  double fixed_step = 1e-4;  ///< rk4 step [s], > 0
  /// The most accepted steps that Step() calls may take towards one t_stop without reaching it
  /// (CVODE's mxstep, which is per output interval); beyond, Step() throws IntegratorError. > 0.
  long max_steps = 1000000;

  /// Refuses an out-of-range value with std::invalid_argument naming the setting, its value and
  /// the allowed range. Every field is checked, whichever method will use it.
  void Validate() const;
};

/// Counters kept by each integrator since Initialize(), summed over restarts.
struct IntegratorStats {
  long steps = 0;            ///< accepted internal steps
  long rhs_evaluations = 0;  ///< calls of the right-hand side (incl. finite-difference Jacobians)
  long restarts = 0;         ///< Reinitialize() calls
  long error_test_failures = 0;   ///< rejected step attempts (local error too large)
  long jacobian_evaluations = 0;  ///< CVODE BDF only
};

/// The right-hand side x' = f(t, x) of an ODE of fixed dimension. Called from the integrators'
/// inner loops: implementations must not allocate. It may throw; the exception propagates out of
/// Step() (for CVODE it is carried across the C library and rethrown), with time() and state() left
/// at the last accepted step.
class OdeRhs {
 public:
  virtual ~OdeRhs() = default;
  virtual void operator()(double t, const double* x, double* xdot) = 0;
};

/// Thrown when an integrator cannot continue (step size underflow, too many steps, CVODE error).
/// The message names the method and the time at which it failed.
class IntegratorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One-step interface over CVODE and Boost.Odeint. The Simulator drives it: Initialize once
/// (allocates), then Step() repeatedly towards a stop time, Reinitialize() after each discrete
/// event (the right-hand side may jump there). Step(), Reinitialize(), InterpolateState() and
/// stats() allocate nothing (cvode-bdf: after one warm-up Step(), see CvodeIntegrator).
/// Only Step() calls the right-hand side: Initialize() and Reinitialize() never do, so a caller
/// whose OdeRhs writes into shared state (the Simulator's context) finds it untouched by them.
/// Misuse (a call before Initialize, t_stop before time(), bad sizes) throws std::logic_error /
/// std::invalid_argument; a method failure throws IntegratorError.
class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual IntegratorKind kind() const = 0;

  /// Sets up the problem of dimension n ≥ 1 at (t0, x0). `rhs` must outlive the integrator. May be
  /// called again to start a new problem (counters restart from zero).
  virtual void Initialize(int n, double t0, const double* x0, OdeRhs* rhs) = 0;
  /// Restarts at (t, x) (x of size n), e.g. after a discrete event; counts as a restart. The
  /// method forgets its history: the next step starts afresh from (t, x) and f(t, x).
  virtual void Reinitialize(double t, const double* x) = 0;
  /// Advances by one internal step, never past t_stop, and returns the time reached (== t_stop
  /// exactly when it lands there). t_stop == time() returns at once; t_stop < time() throws
  /// std::invalid_argument. Throws IntegratorError on failure.
  virtual double Step(double t_stop) = 0;
  /// Current time and state (after the last Step/Initialize/Reinitialize). The state pointer stays
  /// the same from Initialize() on (until the next Initialize() or destruction).
  virtual double time() const = 0;
  virtual const double* state() const = 0;
  /// Writes the n-vector state at t, t within the last step [t_prev, time()], by the method's dense
  /// output (rk4: exact at the end points, cubic Hermite in between). After (re)initialisation,
  /// before any step, only t == time() is allowed. Other t throw std::out_of_range.
  virtual void InterpolateState(double t, double* x) const = 0;
  virtual const IntegratorStats& stats() const = 0;
};

/// Makes an integrator of the given kind (CvodeIntegrator, Dopri5Integrator, Rk4Integrator);
/// validates the settings (std::invalid_argument).
std::unique_ptr<Integrator> MakeIntegrator(IntegratorKind kind, const IntegratorSettings& settings);

}  // namespace forcesync::systems
