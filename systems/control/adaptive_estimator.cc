#include "systems/control/adaptive_estimator.h"

#include <limits>

#include "systems/control/estimator_checks.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

AdaptiveEstimator::AdaptiveEstimator(std::string name, double gamma,
                                     const IntentionEstimate& initial, double period)
    : LeafSystem(std::move(name)), period_(period) {
  const std::string who = "AdaptiveEstimator '" + this->name() + "': ";
  systems::CheckPositive(who + "gamma", gamma);
  systems::CheckPositive(who + "period [s]", period);
  internal::CheckInitialEstimate(who, initial);
  gamma_ = DeclareNumericParameter("gamma", gamma, std::numeric_limits<double>::min(),
                                   internal::kMaxGain);
  f_ = DeclareInputPort<double>("f");
  x_ = DeclareInputPort<double>("x");
  xd_ = DeclareInputPort<double>("xdot");

  Eigen::VectorXd s0(8);
  s0 << initial.x_h_hat, initial.c_h_hat, initial.k1_hat, initial.k2_hat, initial.x_h_hat,
      initial.c_h_hat, initial.k1_hat, initial.k2_hat;
  DeclareDiscreteState(s0);
  DeclarePeriodicDiscreteUpdate(period, 0.0, [this](const Context& c, std::span<double> s) {
    const double f = EvalInput(c, f_), x = EvalInput(c, x_), xd = EvalInput(c, xd_);
    const double dt_gamma = period_ * parameter(c, gamma_);
    for (int i = 0; i < 4; ++i) s[i] = s[4 + i];  // outputs of tick k: θ̂_k
    s[4] -= dt_gamma * f;
    StepAuxiliaryEstimates(dt_gamma, f, x, xd, s.data() + 5);
  });
  estimate_ = DeclareOutputPort<IntentionEstimate>(
      "estimate",
      [this](const Context& c, IntentionEstimate* e) {
        const auto s = discrete_state(c);
        *e = {s[0], s[1], s[2], s[3]};
      },
      Feedthrough::None().TimeInvariant());
}

}  // namespace forcesync::control
