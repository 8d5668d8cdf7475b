#include "control/reference_shaper.h"

#include <cmath>
#include <limits>

#include "control/second_order_discretisation.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

namespace {

SecondOrderStep Shaper(double w, double dt) {
  return DiscretiseSecondOrder(-w * w, -2.0 * w, w * w, dt);
}

std::vector<std::string> StateNames(int n) {
  if (n == 1) return {"x_r", "xdot_r"};
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) {
    names.push_back("X_r[" + std::to_string(i) + "]");
    names.push_back("Xdot_r[" + std::to_string(i) + "]");
  }
  return names;
}

}  // namespace

// Cache layout: [x_r,k (N), ẋ_r,k (N), ẍ_r,k (N), discretisation (9)].
template <int N>
ReferenceShaper<N>::ReferenceShaper(std::string name, double omega, const Signal& initial_position,
                                    double period)
    : LeafSystem(std::move(name)), period_(period) {
  const std::string who = "ReferenceShaper '" + this->name() + "': ";
  systems::CheckPositive(who + "omega [rad/s]", omega);
  systems::CheckParameterRange(who + "omega [rad/s]", omega, 0.0, 1e6);
  systems::CheckPositive(who + "period [s]", period);
  for (int i = 0; i < N; ++i)
    if (!std::isfinite(AxisComponent<N>(initial_position, i)))
      throw systems::ParameterError(who + "initial_position is not finite");
  omega_ =
      DeclareNumericParameter("omega", omega, std::numeric_limits<double>::min(), 1e6, "rad/s");
  // ẍ_r = ω² (x_d − x_r) − 2ω ẋ_r reads ω algebraically: ramped (x_r, ẋ_r are state and stay).
  DeclareParameterRamp(omega_, systems::kBumplessRampTime);
  xd_ = DeclareInputPort<Signal>("X_d");

  Eigen::VectorXd state = Eigen::VectorXd::Zero(2 * N);
  Eigen::VectorXd cache = Eigen::VectorXd::Zero(3 * N + CachedSecondOrderStep::kSize);
  for (int i = 0; i < N; ++i) {
    state[2 * i] = AxisComponent<N>(initial_position, i);
    cache[i] = AxisComponent<N>(initial_position, i);
  }
  CachedSecondOrderStep::Store(omega, 0.0, 0.0, Shaper(omega, period), cache.data() + 3 * N);
  DeclareDiscreteState(state, StateNames(N));
  DeclareCache(cache);
  DeclarePeriodicDiscreteUpdate(period, 0.0, &ReferenceShaper::Update);
  const auto held = Feedthrough::None().TimeInvariant();
  xr_ = DeclareOutputPort<Signal>("X_r", &ReferenceShaper::CalcPosition, held);
  vr_ = DeclareOutputPort<Signal>("Xdot_r", &ReferenceShaper::CalcVelocity, held);
  ar_ = DeclareOutputPort<Signal>("Xddot_r", &ReferenceShaper::CalcAcceleration, held);
}

template <int N>
void ReferenceShaper<N>::Update(const Context& c, std::span<double> s) const {
  const double w = parameter(c, omega_);
  std::span<double> held = mutable_cache(c);
  double* step = held.data() + 3 * N;
  if (!CachedSecondOrderStep::Matches(step, w, 0.0, 0.0))
    CachedSecondOrderStep::Store(w, 0.0, 0.0, Shaper(w, period_), step);
  const SecondOrderStep p = CachedSecondOrderStep::Load(step);
  const Signal& xd = EvalInput(c, xd_);
  for (int i = 0; i < N; ++i) {
    const double xr = s[2 * i], vr = s[2 * i + 1], xdi = AxisComponent<N>(xd, i);
    held[i] = xr;  // outputs of tick k
    held[N + i] = vr;
    held[2 * N + i] = w * w * (xdi - xr) - 2.0 * w * vr;
    s[2 * i] = p.p11 * xr + p.p12 * vr + p.g1 * xdi;
    s[2 * i + 1] = p.p21 * xr + p.p22 * vr + p.g2 * xdi;
  }
}

template <int N>
void ReferenceShaper<N>::CalcHeld(const Context& c, int which, Signal* y) const {
  const auto held = cache(c);
  for (int i = 0; i < N; ++i) AxisComponent<N>(*y, i) = held[which * N + i];
}

template class ReferenceShaper<1>;
template class ReferenceShaper<2>;

}  // namespace forcesync::control
