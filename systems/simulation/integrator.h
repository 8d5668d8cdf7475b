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
  kCvodeAdams,  ///< SUNDIALS CVODE, Adams–Moulton (non-stiff), functional/Newton with dense solver.
  kCvodeBdf,    ///< SUNDIALS CVODE, BDF (stiff), Newton iteration with the dense linear solver.
  kDopri5,      ///< Boost.Odeint runge_kutta_dopri5, error-controlled, dense output.
  kRk4,         ///< Boost.Odeint classic Runge–Kutta 4, fixed step `fixed_step`.
};

/// Parses "cvode-adams", "cvode-bdf", "dopri5", "rk4"; throws std::invalid_argument naming the
/// allowed values otherwise.
IntegratorKind ParseIntegratorKind(std::string_view name);
/// The inverse of ParseIntegratorKind.
std::string_view IntegratorKindName(IntegratorKind kind);

/// Settings shared by all integrators. Tolerances apply to the error-controlled methods; `fixed_step`
/// to rk4 only. Validate() refuses out-of-range values with the setting's name and value.
struct IntegratorSettings {
  double rtol = 1e-6;                ///< relative tolerance, in (0, 1)
  double atol = 1e-8;                ///< absolute tolerance for every component, > 0
  std::vector<double> atol_vector;   ///< per-component absolute tolerance (overrides atol if set)
  double max_step = std::numeric_limits<double>::infinity();  ///< largest step [s], > 0
  double initial_step = 0.0;         ///< first step after (re)initialisation [s], 0 = automatic
  double fixed_step = 1e-4;          ///< rk4 step [s], > 0
  long max_steps = 1000000;          ///< CVODE mxstep per Step() call, > 0

  void Validate() const;
};

/// Counters kept by each integrator since Initialize().
struct IntegratorStats {
  long steps = 0;             ///< accepted internal steps
  long rhs_evaluations = 0;   ///< calls of the right-hand side
  long restarts = 0;          ///< Reinitialize() calls
  long error_test_failures = 0;
  long jacobian_evaluations = 0;
};

/// The right-hand side x' = f(t, x) of an ODE of fixed dimension. Called from the integrators' inner
/// loops: implementations must not allocate.
class OdeRhs {
 public:
  virtual ~OdeRhs() = default;
  virtual void operator()(double t, const double* x, double* xdot) = 0;
};

/// Thrown when an integrator cannot continue (step size underflow, too many steps, CVODE error).
class IntegratorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One-step interface over CVODE and Boost.Odeint. The Simulator drives it: Initialize once
/// (allocates), then Step() repeatedly towards a stop time, Reinitialize() after each discrete event
/// (the right-hand side may jump there). Stepping allocates nothing.
class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual IntegratorKind kind() const = 0;

  /// Sets up the problem of dimension n ≥ 1 at (t0, x0). `rhs` must outlive the integrator.
  virtual void Initialize(int n, double t0, const double* x0, OdeRhs* rhs) = 0;
  /// Restarts at (t, x), e.g. after a discrete event; counts as a restart.
  virtual void Reinitialize(double t, const double* x) = 0;
  /// Advances by one internal step, never past t_stop, and returns the time reached (== t_stop when
  /// it lands there). Throws IntegratorError on failure.
  virtual double Step(double t_stop) = 0;
  /// Current time and state (after the last Step/Initialize/Reinitialize).
  virtual double time() const = 0;
  virtual const double* state() const = 0;
  /// Writes the state at t, t within the last step, by the method's dense output (or exact state at
  /// the step's end points for rk4).
  virtual void InterpolateState(double t, double* x) const = 0;
  virtual const IntegratorStats& stats() const = 0;
};

/// Makes an integrator of the given kind; validates the settings.
std::unique_ptr<Integrator> MakeIntegrator(IntegratorKind kind, const IntegratorSettings& settings);

}  // namespace forcesync::systems
