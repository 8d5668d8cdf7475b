#include "control/adaptive_inner_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

namespace {
constexpr double kMax = 1e12;
constexpr double kTiny = std::numeric_limits<double>::min();
}  // namespace

AdaptiveInnerLoop::AdaptiveInnerLoop(std::string name, std::shared_ptr<const Regressor> regressor,
                                     const TwoLinkGeometry& geometry,
                                     AdaptiveInnerLoopOptions options)
    : LeafSystem(std::move(name)),
      regressor_(std::move(regressor)),
      kinematics_(geometry, "AdaptiveInnerLoop '" + this->name() + "': "),
      compensate_(options.compensate_force),
      period_(options.period),
      sigma_(options.sigma),
      upsilon_max_(options.upsilon_max) {
  const std::string who = "AdaptiveInnerLoop '" + this->name() + "': ";
  if (!regressor_) throw systems::ParameterError(who + "regressor is null");
  P_ = regressor_->num_parameters();
  systems::CheckParameterRange(who + "regressor num_parameters()", P_, 1,
                               Regressor::kMaxParameters);
  systems::CheckPositive(who + "period [s]", options.period);
  systems::CheckPositive(who + "alpha [1/s]", options.alpha);
  systems::CheckPositive(who + "K1 [N m s/rad]", options.K[0]);
  systems::CheckPositive(who + "K2 [N m s/rad]", options.K[1]);
  systems::CheckNonNegative(who + "sigma [1/s]", options.sigma);
  if (!(options.upsilon_max > 0.0))
    throw systems::ParameterError(who + "upsilon_max = " + std::to_string(options.upsilon_max) +
                                  " is out of range; allowed: > 0 (inf = off)");
  if (options.Gamma.size() == 0) options.Gamma = Eigen::VectorXd::Constant(P_, 0.5);
  if (options.Gamma.size() != P_)
    throw systems::ParameterError(who + "Gamma has " + std::to_string(options.Gamma.size()) +
                                  " entries; the regressor has " + std::to_string(P_) +
                                  " parameters");
  if (options.initial_upsilon.size() == 0) options.initial_upsilon = Eigen::VectorXd::Zero(P_);
  if (options.initial_upsilon.size() != P_)
    throw systems::ParameterError(
        who + "initial_upsilon has " + std::to_string(options.initial_upsilon.size()) +
        " entries; the regressor has " + std::to_string(P_) + " parameters");
  for (int i = 0; i < P_; ++i) {
    systems::CheckNonNegative(who + "Gamma" + std::to_string(i + 1), options.Gamma[i]);
    systems::CheckParameterRange(who + "initial_upsilon[" + std::to_string(i) + "]",
                                 options.initial_upsilon[i], -1e300, 1e300);
  }
  upsilon0_ = options.initial_upsilon;
  alpha_ = DeclareNumericParameter("alpha", options.alpha, kTiny, kMax, "1/s");
  K_[0] = DeclareNumericParameter("K1", options.K[0], kTiny, kMax, "N m s/rad");
  K_[1] = DeclareNumericParameter("K2", options.K[1], kTiny, kMax, "N m s/rad");
  // u = Y ῡ + K r with r = ė + α e: α and K act on the error at once, so a change is ramped; the
  // adaptation gains Γ only change how fast ῡ moves (ῡ is state): at once.
  DeclareParameterRamp(alpha_, systems::kBumplessRampTime);
  DeclareParameterRamp(K_[0], systems::kBumplessRampTime);
  DeclareParameterRamp(K_[1], systems::kBumplessRampTime);
  for (int i = 0; i < P_; ++i)
    // Γ_i's unit is (unit of Υ_i)² / (N m rad), with Υ_i's unit set by the regressor: none given.
    gamma_[i] =
        DeclareNumericParameter("Gamma" + std::to_string(i + 1), options.Gamma[i], 0.0, kMax);

  qd_ = DeclareInputPort<Eigen::Vector2d>("q_d");
  wd_ = DeclareInputPort<Eigen::Vector2d>("qdot_d");
  ad_ = DeclareInputPort<Eigen::Vector2d>("qddot_d");
  q_ = DeclareInputPort<Eigen::Vector2d>("q");
  w_ = DeclareInputPort<Eigen::Vector2d>("qdot");
  F_ = DeclareInputPort<Eigen::Vector2d>("F");

  DeclareDiscreteState(options.initial_upsilon, systems::IndexedNames("upsilon_hat", P_));
  Eigen::VectorXd held = Eigen::VectorXd::Zero(4 + P_);
  held.tail(P_) = options.initial_upsilon;
  DeclareCache(held);
  DeclarePeriodicDiscreteUpdate(period_, 0.0, &AdaptiveInnerLoop::Update);
  const auto held_output = Feedthrough::None().TimeInvariant();
  u_ = DeclareOutputPort<Eigen::Vector2d>("u", &AdaptiveInnerLoop::CalcTorque, held_output);
  ups_ =
      DeclareOutputPort<Eigen::VectorXd>("upsilon_hat", &AdaptiveInnerLoop::CalcParameterEstimate,
                                         held_output, Eigen::VectorXd::Zero(P_));
  e_ = DeclareOutputPort<Eigen::Vector2d>("e", &AdaptiveInnerLoop::CalcError, held_output);
}

void AdaptiveInnerLoop::Update(const Context& c, std::span<double> ups) const {
  const Eigen::Vector2d& qd = EvalInput(c, qd_);
  const Eigen::Vector2d& wd = EvalInput(c, wd_);
  const Eigen::Vector2d& ad = EvalInput(c, ad_);
  const Eigen::Vector2d& q = EvalInput(c, q_);
  const Eigen::Vector2d& w = EvalInput(c, w_);
  const double alpha = parameter(c, alpha_);
  const double K[2] = {parameter(c, K_[0]), parameter(c, K_[1])};
  const Eigen::Vector2d e(qd[0] - q[0], qd[1] - q[1]);
  const Eigen::Vector2d ed(wd[0] - w[0], wd[1] - w[1]);
  const Eigen::Vector2d vr(wd[0] + alpha * e[0], wd[1] + alpha * e[1]);
  const Eigen::Vector2d ar(ad[0] + alpha * ed[0], ad[1] + alpha * ed[1]);
  const double r[2] = {ed[0] + alpha * e[0], ed[1] + alpha * e[1]};
  Regressor::Matrix Y(2, P_);
  regressor_->Compute(ar, vr, q, w, &Y);
  // Jᵀ(q) F at the measured q cancels the human's push −F on the plant.
  const Eigen::Vector2d jf = compensate_ ? kinematics_.JacobianTransposeTimes(
                                               TwoLinkKinematics::TrigOf(q), EvalInput(c, F_))
                                         : Eigen::Vector2d::Zero();
  std::span<double> held = mutable_cache(c);
  for (int i = 0; i < 2; ++i) {
    double yu = Y(i, 0) * ups[0];
    for (int k = 1; k < P_; ++k) yu += Y(i, k) * ups[k];
    held[i] = yu + K[i] * r[i] + jf[i];
    held[2 + i] = e[i];
  }
  for (int k = 0; k < P_; ++k) {
    held[4 + k] = ups[k];
    ups[k] += period_ * parameter(c, gamma_[k]) * (Y(0, k) * r[0] + Y(1, k) * r[1]);
    if (sigma_ != 0.0) ups[k] -= period_ * sigma_ * (held[4 + k] - upsilon0_[k]);
    if (upsilon_max_ < std::numeric_limits<double>::infinity())
      ups[k] = std::clamp(ups[k], -upsilon_max_, upsilon_max_);
  }
}

void AdaptiveInnerLoop::CalcTorque(const Context& c, Eigen::Vector2d* u) const {
  const auto held = cache(c);
  *u = Eigen::Vector2d(held[0], held[1]);
}

void AdaptiveInnerLoop::CalcError(const Context& c, Eigen::Vector2d* e) const {
  const auto held = cache(c);
  *e = Eigen::Vector2d(held[2], held[3]);
}

void AdaptiveInnerLoop::CalcParameterEstimate(const Context& c, Eigen::VectorXd* y) const {
  const auto held = cache(c);
  for (int k = 0; k < P_; ++k) (*y)[k] = held[4 + k];
}

}  // namespace forcesync::control
