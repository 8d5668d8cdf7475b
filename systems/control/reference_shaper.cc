#include "systems/control/reference_shaper.h"

#include <limits>

#include "systems/control/second_order_discretisation.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

namespace {
constexpr int kCache = 10;
SecondOrderStep Shaper(double w, double dt) {
  return DiscretiseSecondOrder(-w * w, -2.0 * w, w * w, dt);
}
}  // namespace

ReferenceShaper::ReferenceShaper(std::string name, double omega,
                                 const Eigen::Vector2d& initial_position, double period)
    : LeafSystem(std::move(name)), period_(period) {
  const std::string who = "ReferenceShaper '" + this->name() + "': ";
  systems::CheckPositive(who + "omega [rad/s]", omega);
  systems::CheckParameterRange(who + "omega [rad/s]", omega, 0.0, 1e6);
  systems::CheckPositive(who + "period [s]", period);
  if (!initial_position.allFinite())
    throw systems::ParameterError(who + "initial_position is not finite");
  omega_ = DeclareNumericParameter("omega", omega, std::numeric_limits<double>::min(), 1e6);
  xd_ = DeclareInputPort<Eigen::Vector2d>("X_d");

  Eigen::VectorXd s0 = Eigen::VectorXd::Zero(kCache + CachedSecondOrderStep::kSize);
  s0[0] = initial_position[0];
  s0[1] = initial_position[1];
  s0[4] = initial_position[0];
  s0[5] = initial_position[1];
  CachedSecondOrderStep::Store(omega, 0.0, 0.0, Shaper(omega, period), s0.data() + kCache);
  DeclareDiscreteState(s0);
  DeclarePeriodicDiscreteUpdate(period, 0.0, [this](const Context& c, std::span<double> s) {
    const double w = parameter(c, omega_);
    double* cache = s.data() + kCache;
    if (!CachedSecondOrderStep::Matches(cache, w, 0.0, 0.0))
      CachedSecondOrderStep::Store(w, 0.0, 0.0, Shaper(w, period_), cache);
    const SecondOrderStep p = CachedSecondOrderStep::Load(cache);
    const Eigen::Vector2d& xd = EvalInput(c, xd_);
    for (int i = 0; i < 2; ++i) {
      const double xr = s[i], vr = s[2 + i];
      s[4 + i] = xr;  // outputs of tick k
      s[6 + i] = vr;
      s[8 + i] = w * w * (xd[i] - xr) - 2.0 * w * vr;
      s[i] = p.p11 * xr + p.p12 * vr + p.g1 * xd[i];
      s[2 + i] = p.p21 * xr + p.p22 * vr + p.g2 * xd[i];
    }
  });
  auto held = [this](int begin) {
    return [this, begin](const Context& c, Eigen::Vector2d* y) {
      const auto s = discrete_state(c);
      *y = Eigen::Vector2d(s[begin], s[begin + 1]);
    };
  };
  xr_ = DeclareOutputPort<Eigen::Vector2d>("X_r", held(4), Feedthrough::None().TimeInvariant());
  vr_ = DeclareOutputPort<Eigen::Vector2d>("Xdot_r", held(6), Feedthrough::None().TimeInvariant());
  ar_ = DeclareOutputPort<Eigen::Vector2d>("Xddot_r", held(8), Feedthrough::None().TimeInvariant());
}

}  // namespace forcesync::control
