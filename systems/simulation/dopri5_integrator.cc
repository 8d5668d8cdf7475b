#include "systems/simulation/dopri5_integrator.h"

#include <algorithm>
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/range/iterator_range.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "systems/simulation/odeint_system.h"

namespace forcesync::systems {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// A step may be stretched by this fraction to land on t_stop instead of leaving a sliver
// (Hairer's DOPRI5 uses the same 1 %).
constexpr double kLandingStretch = 0.01;
constexpr int kMaxAttemptsPerStep = 100;
// Error estimates above this (and NaN) are clamped: the step is rejected and shrunk by 5x.
constexpr double kErrorCeiling = 1e300;

// odeint's error checker, with a per-component absolute tolerance and NaN/Inf detection.
class ToleranceErrorChecker {
 public:
  ToleranceErrorChecker() = default;
  // `atol` (n_atol entries, or none: then atol_scalar for all) and `non_finite` must outlive it.
  ToleranceErrorChecker(double rtol, const double* atol, std::size_t n_atol, double atol_scalar,
                        bool* non_finite)
      : rtol_(rtol),
        atol_(atol),
        n_atol_(n_atol),
        atol_scalar_(atol_scalar),
        non_finite_(non_finite) {}

  template <class Algebra, class StateIn, class DerivIn, class Err, class Time>
  double error(Algebra& /*algebra*/, const StateIn& x_old, const DerivIn& /*dxdt_old*/, Err& x_err,
               Time /*dt*/) const {
    double worst = 0.0;
    bool non_finite = false;
    for (std::size_t i = 0; i < x_old.size(); ++i) {
      const double atol = n_atol_ != 0 ? atol_[i] : atol_scalar_;
      double ratio = std::abs(x_err[i]) / (atol + rtol_ * std::abs(x_old[i]));
      if (!(ratio <= kErrorCeiling)) {  // NaN or Inf (or absurdly large)
        non_finite = non_finite || !std::isfinite(ratio);
        ratio = kErrorCeiling;
      }
      worst = std::max(worst, ratio);
    }
    if (non_finite_ != nullptr) *non_finite_ = non_finite;
    return worst;
  }

 private:
  double rtol_ = 1e-6;
  const double* atol_ = nullptr;
  std::size_t n_atol_ = 0;
  double atol_scalar_ = 1e-8;
  bool* non_finite_ = nullptr;
};

using Stepper = odeint::runge_kutta_dopri5<State>;
using Controlled = odeint::controlled_runge_kutta<
    Stepper, ToleranceErrorChecker, odeint::default_step_adjuster<double, double>,
    odeint::initially_resizer, odeint::explicit_error_stepper_fsal_tag>;

using CountingSystem = internal::OdeintCountingSystem;
using internal::DescribeDouble;

}  // namespace

struct Dopri5Integrator::Impl {
  explicit Impl(const IntegratorSettings& s) : settings(s) {}

  void RequireInitialized(const char* function) const {
    if (rhs == nullptr) {
      throw std::logic_error(std::string("dopri5: ") + function + " called before Initialize()");
    }
  }
  CountingSystem system() { return CountingSystem{rhs, &stats.rhs_evaluations}; }
  double Weight(std::size_t i, double x_i) const {
    const double atol = settings.atol_vector.empty() ? settings.atol : settings.atol_vector[i];
    return atol + settings.rtol * std::abs(x_i);
  }
  // Forgets the history: the next Step() starts afresh from (t, x).
  void Restart();
  // Evaluates dxdt at (t, x) and chooses the first step (the first Step() after a Restart()).
  void Start();
  double EstimateInitialStep();

  const IntegratorSettings settings;
  Controlled controlled;
  OdeRhs* rhs = nullptr;
  int n = 0;

  double t = 0.0;
  State x, dxdt;          // accepted state and its derivative at t (FSAL)
  State x_old, dxdt_old;  // start of the last accepted step, for the dense output
  double t_old = 0.0;
  double h_last = 0.0;            // length of the last accepted step: t_old + h_last is its end
  State x_new, dxdt_new;          // the attempt
  double dt = 0.0;                // proposal for the next step
  bool started = false;           // dxdt and dt are valid for (t, x)
  bool error_non_finite = false;  // set by the error checker for the last attempt

  long steps_since_init = 0;
  double current_t_stop = std::numeric_limits<double>::quiet_NaN();
  long steps_towards_stop = 0;
  IntegratorStats stats;
};

double Dopri5Integrator::Impl::EstimateInitialStep() {
  // Hairer, Nørsett & Wanner, Solving ODEs I, II.4 (DOPRI5's HINIT), with the error weights.
  double d0 = 0.0;
  double d1 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double w = Weight(i, x[i]);
    d0 += (x[i] / w) * (x[i] / w);
    d1 += (dxdt[i] / w) * (dxdt[i] / w);
  }
  d0 = std::sqrt(d0 / n);
  d1 = std::sqrt(d1 / n);
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, settings.max_step);
  for (int i = 0; i < n; ++i) x_new[i] = x[i] + h0 * dxdt[i];
  system()(x_new, dxdt_new, t + h0);
  double d2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = (dxdt_new[i] - dxdt[i]) / Weight(i, x[i]);
    d2 += r * r;
  }
  d2 = std::sqrt(d2 / n) / h0;
  const double d = std::max(d1, d2);
  const double h1 = d <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / d, 1.0 / 5.0);
  const double h = std::min({100.0 * h0, h1, settings.max_step});
  return std::isfinite(h) && h > 0.0 ? h : 1e-6;
}

void Dopri5Integrator::Impl::Restart() {
  started = false;
  t_old = t;
  h_last = 0.0;
  steps_since_init = 0;
  current_t_stop = std::numeric_limits<double>::quiet_NaN();
  steps_towards_stop = 0;
}

void Dopri5Integrator::Impl::Start() {
  system()(x, dxdt, t);
  dt = settings.initial_step > 0.0 ? settings.initial_step : EstimateInitialStep();
  started = true;
}

Dopri5Integrator::Dopri5Integrator(const IntegratorSettings& settings) {
  settings.Validate();
  impl_ = std::make_unique<Impl>(settings);
}

Dopri5Integrator::~Dopri5Integrator() = default;

void Dopri5Integrator::Initialize(int n, double t0, const double* x0, OdeRhs* rhs) {
  Impl& m = *impl_;
  if (n < 1) {
    throw std::invalid_argument("dopri5: Initialize: n = " + std::to_string(n) + " must be >= 1");
  }
  if (x0 == nullptr || rhs == nullptr) {
    throw std::invalid_argument("dopri5: Initialize: x0 and rhs must not be null");
  }
  if (!std::isfinite(t0)) throw std::invalid_argument("dopri5: Initialize: t0 is not finite");
  const auto& atol_vector = m.settings.atol_vector;
  if (!atol_vector.empty() && atol_vector.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument(
        "dopri5: IntegratorSettings: atol_vector has " + std::to_string(atol_vector.size()) +
        " entries; allowed: empty or " + std::to_string(n) + " (the state size)");
  }
  m.n = n;
  m.rhs = rhs;
  m.t = t0;
  m.x.assign(x0, x0 + n);
  for (State* v : {&m.dxdt, &m.x_old, &m.dxdt_old, &m.x_new, &m.dxdt_new}) v->assign(n, 0.0);
  m.controlled =
      Controlled(ToleranceErrorChecker(m.settings.rtol, atol_vector.data(), atol_vector.size(),
                                       m.settings.atol, &m.error_non_finite));
  // Size every odeint buffer now, so that the first Step() does not allocate.
  m.controlled.adjust_size(m.x);
  m.controlled.stepper().adjust_size(m.x);
  m.stats = IntegratorStats{};
  m.Restart();
}

void Dopri5Integrator::Reinitialize(double t, const double* x) {
  Impl& m = *impl_;
  m.RequireInitialized("Reinitialize");
  if (!std::isfinite(t)) throw std::invalid_argument("dopri5: Reinitialize: t is not finite");
  m.t = t;
  std::copy(x, x + m.n, m.x.begin());
  ++m.stats.restarts;
  m.Restart();
}

double Dopri5Integrator::Step(double t_stop) {
  Impl& m = *impl_;
  m.RequireInitialized("Step");
  if (!(t_stop >= m.t)) {
    throw std::invalid_argument("dopri5: Step: t_stop = " + DescribeDouble(t_stop) +
                                " is before the current time t = " + DescribeDouble(m.t));
  }
  if (t_stop == m.t) return m.t;
  if (t_stop != m.current_t_stop) {
    m.current_t_stop = t_stop;
    m.steps_towards_stop = 0;
  }
  if (m.steps_towards_stop >= m.settings.max_steps) {
    throw IntegratorError("dopri5: max_steps = " + std::to_string(m.settings.max_steps) +
                          " steps taken at t = " + DescribeDouble(m.t) +
                          " without reaching t_stop = " + DescribeDouble(t_stop));
  }

  if (!m.started) m.Start();  // here, not in (Re)Initialize: those never call the rhs
  for (int attempt = 1;; ++attempt) {
    const double remaining = t_stop - m.t;
    double h = std::min(m.dt, m.settings.max_step);
    const bool lands = h * (1.0 + kLandingStretch) >= remaining;
    if (lands) h = remaining;
    double t_attempt = m.t;
    double dt_io = h;
    const odeint::controlled_step_result result =
        m.controlled.try_step(m.system(), m.x, m.dxdt, t_attempt, m.x_new, m.dxdt_new, dt_io);
    if (result == odeint::success) {
      m.x_old.swap(m.x_new);  // x_old <- the new state, x_new <- scratch
      std::swap_ranges(m.x.begin(), m.x.end(), m.x_old.begin());  // x <- new, x_old <- old
      m.dxdt_old.swap(m.dxdt_new);
      std::swap_ranges(m.dxdt.begin(), m.dxdt.end(), m.dxdt_old.begin());
      m.t_old = m.t;
      m.h_last = h;
      m.t = lands ? t_stop : t_attempt;
      // A step cut short to land on t_stop says nothing against the previous proposal.
      m.dt = lands ? std::max(dt_io, m.dt) : dt_io;
      ++m.stats.steps;
      ++m.steps_since_init;
      m.steps_towards_stop = lands ? 0 : m.steps_towards_stop + 1;
      return m.t;
    }
    ++m.stats.error_test_failures;
    m.dt = dt_io;
    if (!(m.dt > 0.0) || m.t + m.dt == m.t || attempt >= kMaxAttemptsPerStep) {
      std::string message = "dopri5: step size underflow at t = " + DescribeDouble(m.t) +
                            " (proposed dt = " + DescribeDouble(m.dt) + " after " +
                            std::to_string(attempt) + " rejected attempts";
      if (m.error_non_finite) message += "; the error estimate is NaN or Inf";
      message += ")";
      throw IntegratorError(message);
    }
  }
}

double Dopri5Integrator::time() const { return impl_->t; }

const double* Dopri5Integrator::state() const { return impl_->x.data(); }

void Dopri5Integrator::InterpolateState(double t, double* x) const {
  const Impl& m = *impl_;
  m.RequireInitialized("InterpolateState");
  if (t == m.t) {
    std::copy(m.x.begin(), m.x.end(), x);
    return;
  }
  const double t_end = m.t_old + m.h_last;
  const double fuzz = 4.0 * kEpsilon * std::max(std::abs(m.t_old), std::abs(m.t));
  if (m.steps_since_init == 0 || t < m.t_old - fuzz || t > std::max(t_end, m.t) + fuzz) {
    throw std::out_of_range("dopri5: InterpolateState: t = " + DescribeDouble(t) +
                            " is outside the last step [" + DescribeDouble(m.t_old) + ", " +
                            DescribeDouble(m.t) + "]");
  }
  auto out = boost::make_iterator_range(x, x + m.n);
  m.controlled.stepper().calc_state(t, out, m.x_old, m.dxdt_old, m.t_old, m.x, m.dxdt, t_end);
}

const IntegratorStats& Dopri5Integrator::stats() const { return impl_->stats; }

}  // namespace forcesync::systems
