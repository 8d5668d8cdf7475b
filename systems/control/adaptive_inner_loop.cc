#include "systems/control/adaptive_inner_loop.h"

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
      geometry_(geometry),
      compensate_(options.compensate_force),
      period_(options.period) {
  const std::string who = "AdaptiveInnerLoop '" + this->name() + "': ";
  if (!regressor_) throw systems::ParameterError(who + "regressor is null");
  P_ = regressor_->num_parameters();
  systems::CheckParameterRange(who + "regressor num_parameters()", P_, 1,
                               Regressor::kMaxParameters);
  internal::CheckGeometry(who, geometry);
  systems::CheckPositive(who + "period [s]", options.period);
  systems::CheckPositive(who + "alpha [1/s]", options.alpha);
  systems::CheckPositive(who + "K1 [N m s/rad]", options.K[0]);
  systems::CheckPositive(who + "K2 [N m s/rad]", options.K[1]);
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
  alpha_ = DeclareNumericParameter("alpha", options.alpha, kTiny, kMax);
  K_[0] = DeclareNumericParameter("K1", options.K[0], kTiny, kMax);
  K_[1] = DeclareNumericParameter("K2", options.K[1], kTiny, kMax);
  for (int i = 0; i < P_; ++i)
    gamma_[i] =
        DeclareNumericParameter("Gamma" + std::to_string(i + 1), options.Gamma[i], 0.0, kMax);

  qd_ = DeclareInputPort<Eigen::Vector2d>("q_d");
  wd_ = DeclareInputPort<Eigen::Vector2d>("qdot_d");
  ad_ = DeclareInputPort<Eigen::Vector2d>("qddot_d");
  q_ = DeclareInputPort<Eigen::Vector2d>("q");
  w_ = DeclareInputPort<Eigen::Vector2d>("qdot");
  F_ = DeclareInputPort<Eigen::Vector2d>("F");

  Eigen::VectorXd s0 = Eigen::VectorXd::Zero(4 + 2 * P_);
  s0.segment(4, P_) = options.initial_upsilon;
  s0.segment(4 + P_, P_) = options.initial_upsilon;
  DeclareDiscreteState(s0);
  DeclarePeriodicDiscreteUpdate(period_, 0.0, [this](const Context& c, std::span<double> s) {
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
    // Jᵀ(q) F at the measured q (J of (2)).
    double jf[2] = {0.0, 0.0};
    if (compensate_) {
      const Eigen::Vector2d& F = EvalInput(c, F_);
      const double l1 = geometry_.l1, l2 = geometry_.l2;
      const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
      const double s2 = std::sin(q[1]), c2 = std::cos(q[1]);
      const double s12 = s1 * c2 + c1 * s2, c12 = c1 * c2 - s1 * s2;
      const double j11 = -l1 * s1 - l2 * s12, j12 = -l2 * s12;
      const double j21 = l1 * c1 + l2 * c12, j22 = l2 * c12;
      jf[0] = j11 * F[0] + j21 * F[1];
      jf[1] = j12 * F[0] + j22 * F[1];
    }
    double* held = s.data() + 4;
    double* ups = s.data() + 4 + P_;
    for (int i = 0; i < 2; ++i) {
      double yu = Y(i, 0) * ups[0];
      for (int k = 1; k < P_; ++k) yu += Y(i, k) * ups[k];
      s[i] = yu + K[i] * r[i] + jf[i];
      s[2 + i] = e[i];
    }
    for (int k = 0; k < P_; ++k) {
      held[k] = ups[k];
      ups[k] += period_ * parameter(c, gamma_[k]) * (Y(0, k) * r[0] + Y(1, k) * r[1]);
    }
  });
  auto pair = [this](int begin) {
    return [this, begin](const Context& c, Eigen::Vector2d* y) {
      const auto s = discrete_state(c);
      *y = Eigen::Vector2d(s[begin], s[begin + 1]);
    };
  };
  u_ = DeclareOutputPort<Eigen::Vector2d>("u", pair(0), Feedthrough::None().TimeInvariant());
  ups_ = DeclareOutputPort<Eigen::VectorXd>(
      "upsilon_hat",
      [this](const Context& c, Eigen::VectorXd* y) {
        const auto s = discrete_state(c);
        for (int k = 0; k < P_; ++k) (*y)[k] = s[4 + k];
      },
      Feedthrough::None().TimeInvariant(), Eigen::VectorXd::Zero(P_));
  e_ = DeclareOutputPort<Eigen::Vector2d>("e", pair(2), Feedthrough::None().TimeInvariant());
}

}  // namespace forcesync::control
