#include "control/learning_estimator.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "control/estimator_checks.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

namespace {

int WholeTicks(const std::string& who, double span, double dt) {
  const double n = span / dt;
  const double rounded = std::round(n);
  if (!(std::abs(n - rounded) <= 1e-9 * std::max(1.0, rounded)) || rounded < 1.0 || rounded > 1e8) {
    std::ostringstream s;
    s.precision(10);
    s << who << "learning period T [s] = " << span
      << " is not allowed; it must be a whole multiple (1 to 1e8 times) of the controller period "
      << "dt = " << dt << " s (T/dt = " << n << ")";
    throw systems::ParameterError(s.str());
  }
  return static_cast<int>(rounded);
}

}  // namespace

LearningEstimator::LearningEstimator(std::string name, double gamma, double learning_period,
                                     const IntentionEstimate& initial, LearningSeed seed,
                                     double period, const IntentionLawOptions& law)
    : LeafSystem(std::move(name)),
      period_(period),
      x_start_(initial.x_h_hat),
      seed_(seed),
      law_(law),
      initial_aux_{initial.c_h_hat, initial.k1_hat, initial.k2_hat} {
  const std::string who = "LearningEstimator '" + this->name() + "': ";
  systems::CheckPositive(who + "gamma", gamma);
  systems::CheckPositive(who + "period [s]", period);
  systems::CheckPositive(who + "learning period T [s]", learning_period);
  internal::CheckInitialEstimate(who, initial);
  n_ = WholeTicks(who, learning_period, period);
  law.Validate(who);
  if (law.sigma * learning_period > 1.0) {
    std::ostringstream s;
    s << who << "sigma [1/s] = " << law.sigma << " is out of range; the learning law forgets "
      << "sigma*T of its memory per period, so sigma <= 1/T = " << 1.0 / learning_period;
    throw systems::ParameterError(s.str());
  }
  gamma_ = DeclareNumericParameter("gamma", gamma, std::numeric_limits<double>::min(),
                                   internal::kMaxGain, "m/N");
  // x̂_h(t) = x̂_h(t − T) − γ f reads γ algebraically: ramped, so the estimate does not jump.
  DeclareParameterRamp(gamma_, systems::kBumplessRampTime);
  f_ = DeclareInputPort<double>("f");
  x_ = DeclareInputPort<double>("x");
  xd_ = DeclareInputPort<double>("xdot");
  fp_ = DeclareInputPort<double>("f_filtered");

  Eigen::VectorXd s0 = Eigen::VectorXd::Zero(kMemoryBegin + n_);
  s0.head<3>() << initial.c_h_hat, initial.k1_hat, initial.k2_hat;
  DeclareDiscreteState(s0, systems::JoinNames({{"c_h_hat", "k1_hat", "k2_hat"},
                                               systems::IndexedNames("memory", n_)}));
  DeclareCache(Eigen::Vector4d(initial.x_h_hat, initial.c_h_hat, initial.k1_hat, initial.k2_hat));
  DeclarePeriodicDiscreteUpdate(period, 0.0, &LearningEstimator::Update);
  estimate_ = DeclareOutputPort<IntentionEstimate>("estimate", &LearningEstimator::CalcEstimate,
                                                   Feedthrough::None().TimeInvariant());
}

void LearningEstimator::Update(const Context& c, std::span<double> s) const {
  const double f = EvalInput(c, f_), x = EvalInput(c, x_), xd = EvalInput(c, xd_);
  const double gamma = parameter(c, gamma_);
  const long k = std::lround(c.time() / period_);
  double& memory = s[kMemoryBegin + static_cast<int>(k % n_)];
  const double fa = DeadZone(f, law_.dead_zone);
  // σ-modification of (20): x̂_h(t−T) forgets σT of its distance to x_start (0 when σ = 0).
  const double forget = law_.sigma * period_ * n_;
  auto remembered = [&](double previous) {
    return law_.sigma == 0.0 ? previous : previous - forget * (previous - x_start_);
  };
  double used;
  if (k < n_) {  // first period: the seed
    switch (seed_) {
      case LearningSeed::kImpedance: {
        const double seed = x_start_ - EvalInput(c, fp_);
        used = seed;
        memory = remembered(seed) - gamma * fa;
        break;
      }
      case LearningSeed::kConstant:
        used = x_start_ - gamma * fa;
        memory = used;
        break;
      case LearningSeed::kZero:
      default:
        used = remembered(0.0) - gamma * fa;
        memory = used;
        break;
    }
  } else {
    used = remembered(memory) - gamma * fa;
    memory = used;
  }
  std::span<double> held = mutable_cache(c);
  held[0] = used;
  held[1] = s[0];  // ĉ_h, k̂1, k̂2 of tick k (pre-update)
  held[2] = s[1];
  held[3] = s[2];
  StepAuxiliaryEstimates(period_, gamma, f, x, xd, law_, initial_aux_, s.data());
}

void LearningEstimator::CalcEstimate(const Context& c, IntentionEstimate* e) const {
  const auto held = cache(c);
  *e = {held[0], held[1], held[2], held[3]};
}

}  // namespace forcesync::control
