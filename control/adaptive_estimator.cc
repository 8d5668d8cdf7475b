#include "control/adaptive_estimator.h"

#include <limits>

#include "control/estimator_checks.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

AdaptiveEstimator::AdaptiveEstimator(std::string name, double gamma,
                                     const IntentionEstimate& initial, double period,
                                     const IntentionLawOptions& law)
    : LeafSystem(std::move(name)), period_(period), law_(law), initial_(initial) {
  const std::string who = "AdaptiveEstimator '" + this->name() + "': ";
  systems::CheckPositive(who + "gamma", gamma);
  systems::CheckPositive(who + "period [s]", period);
  internal::CheckInitialEstimate(who, initial);
  law.Validate(who);
  gamma_ = DeclareNumericParameter("gamma", gamma, std::numeric_limits<double>::min(),
                                   internal::kMaxGain, "m/(N s)");
  f_ = DeclareInputPort<double>("f");
  x_ = DeclareInputPort<double>("x");
  xd_ = DeclareInputPort<double>("xdot");
  const Eigen::Vector4d theta0(initial.x_h_hat, initial.c_h_hat, initial.k1_hat, initial.k2_hat);
  DeclareDiscreteState(theta0, {"x_h_hat", "c_h_hat", "k1_hat", "k2_hat"});
  DeclareCache(theta0);
  DeclarePeriodicDiscreteUpdate(period, 0.0, &AdaptiveEstimator::Update);
  estimate_ = DeclareOutputPort<IntentionEstimate>("estimate", &AdaptiveEstimator::CalcEstimate,
                                                   Feedthrough::None().TimeInvariant());
}

void AdaptiveEstimator::Update(const Context& c, std::span<double> theta) const {
  const double f = EvalInput(c, f_), x = EvalInput(c, x_), xd = EvalInput(c, xd_);
  const double gamma = parameter(c, gamma_);
  const double dt_gamma = law_.RateStep(period_) * gamma;
  std::span<double> held = mutable_cache(c);
  for (int i = 0; i < 4; ++i) held[i] = theta[i];  // the output of tick k: θ̂_k
  const double leak = law_.sigma * period_ * (theta[0] - initial_.x_h_hat);
  theta[0] -= dt_gamma * DeadZone(f, law_.dead_zone);
  if (law_.sigma != 0.0) theta[0] -= leak;
  const double initial_aux[3] = {initial_.c_h_hat, initial_.k1_hat, initial_.k2_hat};
  StepAuxiliaryEstimates(period_, gamma, f, x, xd, law_, initial_aux, theta.data() + 1);
}

void AdaptiveEstimator::CalcEstimate(const Context& c, IntentionEstimate* e) const {
  const auto held = cache(c);
  *e = {held[0], held[1], held[2], held[3]};
}

}  // namespace forcesync::control
