#include "systems/simulation/rk4_integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "systems/simulation/odeint_system.h"

namespace forcesync::systems {
namespace {

using State = std::vector<double>;

// A step this close (relative to fixed_step) to t_stop is stretched to land on it.
constexpr double kLandingSlack = 1e-6;

using internal::DescribeDouble;

}  // namespace

struct Rk4Integrator::Impl {
  explicit Impl(const IntegratorSettings& s) : settings(s) {}

  void RequireInitialized(const char* function) const {
    if (rhs == nullptr) {
      throw std::logic_error(std::string("rk4: ") + function + " called before Initialize()");
    }
  }
  void Evaluate(double time, const double* state, double* derivative) {
    ++stats.rhs_evaluations;
    (*rhs)(time, state, derivative);
  }
  /// One classic RK4 step of size h from (t, x) with k1 = dxdt into x_new. Sizes up to 8 run
  /// through a version with the size known at compile time (fully unrolled loops: for the
  /// handful of states of a plant the loop control costs more than the arithmetic).
  void ClassicStep(double h) {
    switch (n) {
      case 1:
        return ClassicStepOf<1>(h);
      case 2:
        return ClassicStepOf<2>(h);
      case 3:
        return ClassicStepOf<3>(h);
      case 4:
        return ClassicStepOf<4>(h);
      case 5:
        return ClassicStepOf<5>(h);
      case 6:
        return ClassicStepOf<6>(h);
      case 7:
        return ClassicStepOf<7>(h);
      case 8:
        return ClassicStepOf<8>(h);
      default:
        return ClassicStepOf<0>(h);
    }
  }
  /// N > 0: n == N; N == 0: any n. The vectors are distinct slices of one buffer (restrict).
  template <int N>
  void ClassicStepOf(double h) {
    const int size = N > 0 ? N : n;
    const double half = 0.5 * h;
    const double* __restrict xs = x;
    const double* __restrict k1 = dxdt;
    double* __restrict tmp = x_tmp;
    for (int i = 0; i < size; ++i) tmp[i] = xs[i] + half * k1[i];
    Evaluate(t + half, x_tmp, k2);
    const double* __restrict s2 = k2;
    for (int i = 0; i < size; ++i) tmp[i] = xs[i] + half * s2[i];
    Evaluate(t + half, x_tmp, k3);
    const double* __restrict s3 = k3;
    for (int i = 0; i < size; ++i) tmp[i] = xs[i] + h * s3[i];
    Evaluate(t + h, x_tmp, k4);
    const double sixth = h / 6.0;
    const double* __restrict s4 = k4;
    double* __restrict out = x_new;
    for (int i = 0; i < size; ++i)
      out[i] = xs[i] + sixth * (k1[i] + 2.0 * s2[i] + 2.0 * s3[i] + s4[i]);
  }
  // Forgets the history and starts a new run of steps at t; the next Step() evaluates f(t, x).
  void Restart() {
    has_derivative = false;
    t_old = t;
    steps_since_init = 0;
    run_start = t;
    run_steps = 0;
  }

  const IntegratorSettings settings;
  OdeRhs* rhs = nullptr;
  int n = 0;

  // One allocation (Initialize) holds every vector below, n doubles each. x stays where it is (the
  // state() pointer is stable); the others are swapped by pointer as steps are accepted.
  State buffer;
  double t = 0.0;
  double* x = nullptr;          // state at t
  double* dxdt = nullptr;       // derivative at t
  bool has_derivative = false;  // dxdt is f(t, x)
  double* x_old = nullptr;      // start of the last step
  double* dxdt_old = nullptr;
  double t_old = 0.0;
  double* x_new = nullptr;  // the step being computed
  double* dxdt_new = nullptr;
  double *k2 = nullptr, *k3 = nullptr, *k4 = nullptr, *x_tmp = nullptr;  // stages

  long steps_since_init = 0;
  double run_start = 0.0;  // times are run_start + run_steps * fixed_step, until t_stop is hit
  long run_steps = 0;
  IntegratorStats stats;
};

Rk4Integrator::Rk4Integrator(const IntegratorSettings& settings) {
  settings.Validate();
  impl_ = std::make_unique<Impl>(settings);
}

Rk4Integrator::~Rk4Integrator() = default;

void Rk4Integrator::Initialize(int n, double t0, const double* x0, OdeRhs* rhs) {
  Impl& m = *impl_;
  if (n < 1) {
    throw std::invalid_argument("rk4: Initialize: n = " + std::to_string(n) + " must be >= 1");
  }
  if (x0 == nullptr || rhs == nullptr) {
    throw std::invalid_argument("rk4: Initialize: x0 and rhs must not be null");
  }
  if (!std::isfinite(t0)) throw std::invalid_argument("rk4: Initialize: t0 is not finite");
  m.n = n;
  m.rhs = rhs;
  m.t = t0;
  m.buffer.assign(static_cast<size_t>(10) * static_cast<size_t>(n), 0.0);
  double* next = m.buffer.data();
  for (double** v : {&m.x, &m.dxdt, &m.x_old, &m.dxdt_old, &m.x_new, &m.dxdt_new, &m.k2, &m.k3,
                     &m.k4, &m.x_tmp}) {
    *v = next;
    next += n;
  }
  std::copy(x0, x0 + n, m.x);
  m.stats = IntegratorStats{};
  m.Restart();
}

void Rk4Integrator::Reinitialize(double t, const double* x) {
  Impl& m = *impl_;
  m.RequireInitialized("Reinitialize");
  if (!std::isfinite(t)) throw std::invalid_argument("rk4: Reinitialize: t is not finite");
  m.t = t;
  std::copy(x, x + m.n, m.x);
  ++m.stats.restarts;
  m.Restart();
}

double Rk4Integrator::Step(double t_stop) {
  Impl& m = *impl_;
  m.RequireInitialized("Step");
  if (!(t_stop >= m.t)) {
    throw std::invalid_argument("rk4: Step: t_stop = " + DescribeDouble(t_stop) +
                                " is before the current time t = " + DescribeDouble(m.t));
  }
  if (t_stop == m.t) return m.t;
  const double h_fixed = m.settings.fixed_step;
  const double remaining = t_stop - m.t;
  const bool lands = remaining <= h_fixed * (1.0 + kLandingSlack);
  const double h = lands ? remaining : h_fixed;

  if (!m.has_derivative) {  // here, not in (Re)Initialize: those never call the rhs
    m.Evaluate(m.t, m.x, m.dxdt);
    m.has_derivative = true;
  }
  m.ClassicStep(h);
  m.Evaluate(m.t + h, m.x_new, m.dxdt_new);

  // Commit (nothing above changed the accepted state, so an exception leaves it intact): the old
  // state moves to x_old, the new one into x (whose address is fixed); the derivatives rotate.
  std::swap(m.x_old, m.x_new);
  std::swap_ranges(m.x, m.x + m.n, m.x_old);
  double* const free_derivative = m.dxdt_old;
  m.dxdt_old = m.dxdt;
  m.dxdt = m.dxdt_new;
  m.dxdt_new = free_derivative;
  m.t_old = m.t;
  if (lands) {
    m.t = t_stop;
    m.run_start = t_stop;
    m.run_steps = 0;
  } else {
    ++m.run_steps;
    m.t = m.run_start + static_cast<double>(m.run_steps) * h_fixed;
  }
  ++m.stats.steps;
  ++m.steps_since_init;
  return m.t;
}

double Rk4Integrator::time() const { return impl_->t; }

const double* Rk4Integrator::state() const { return impl_->x; }

void Rk4Integrator::InterpolateState(double t, double* x) const {
  const Impl& m = *impl_;
  m.RequireInitialized("InterpolateState");
  if (t == m.t) {
    std::copy(m.x, m.x + m.n, x);
    return;
  }
  if (m.steps_since_init > 0 && t == m.t_old) {
    std::copy(m.x_old, m.x_old + m.n, x);
    return;
  }
  if (m.steps_since_init == 0 || !(t > m.t_old && t < m.t)) {
    throw std::out_of_range("rk4: InterpolateState: t = " + DescribeDouble(t) +
                            " is outside the last step [" + DescribeDouble(m.t_old) + ", " +
                            DescribeDouble(m.t) + "]");
  }
  // Cubic Hermite on [t_old, t] with the end values and end derivatives.
  const double h = m.t - m.t_old;
  const double s = (t - m.t_old) / h;
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
  const double h10 = (s3 - 2.0 * s2 + s) * h;
  const double h01 = -2.0 * s3 + 3.0 * s2;
  const double h11 = (s3 - s2) * h;
  for (int i = 0; i < m.n; ++i) {
    x[i] = h00 * m.x_old[i] + h10 * m.dxdt_old[i] + h01 * m.x[i] + h11 * m.dxdt[i];
  }
}

const IntegratorStats& Rk4Integrator::stats() const { return impl_->stats; }

}  // namespace forcesync::systems
