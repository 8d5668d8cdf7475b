#include "control/rbf_estimator.h"

#include <cmath>
#include <limits>

#include "control/estimator_checks.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

int RbfNetwork::num_gaussians() const {
  if (!centres.empty()) return static_cast<int>(centres.size());
  long n = 1;
  for (const auto& l : grid_levels) n *= static_cast<long>(l.size());
  return n > RbfEstimator::kMaxBases ? RbfEstimator::kMaxBases + 1 : static_cast<int>(n);
}

RbfNetwork RbfNetwork::Recipe() {
  RbfNetwork n;
  n.scaling.f_scale = 5.0;
  n.scaling.x_center = 0.2;
  n.scaling.x_scale = 0.1;
  n.scaling.xdot_scale = 0.5;
  n.grid_levels = {std::vector<double>{-1.0, 0.0, 1.0}, std::vector<double>{-1.0, 0.0, 1.0},
                   std::vector<double>{-1.0, 0.0, 1.0}};
  n.widths = {2.0};
  n.epsilon = 1e-4;
  n.constant_basis = true;
  return n;
}

RbfEstimator::RbfEstimator(std::string name, double gamma, RbfNetwork network,
                           const IntentionEstimate& initial, double period,
                           const IntentionLawOptions& law)
    : LeafSystem(std::move(name)),
      network_(std::move(network)),
      period_(period),
      law_(law),
      initial_aux_{initial.c_h_hat, initial.k1_hat, initial.k2_hat} {
  const std::string who = "RbfEstimator '" + this->name() + "': ";
  systems::CheckPositive(who + "gamma", gamma);
  systems::CheckPositive(who + "period [s]", period);
  systems::CheckNonNegative(who + "epsilon [m]", network_.epsilon);
  internal::CheckInitialEstimate(who, initial);
  law.Validate(who);
  const RbfInputScaling& sc = network_.scaling;
  systems::CheckPositive(who + "scaling.f_scale [N]", sc.f_scale);
  systems::CheckPositive(who + "scaling.x_scale [m]", sc.x_scale);
  systems::CheckPositive(who + "scaling.xdot_scale [m/s]", sc.xdot_scale);
  systems::CheckParameterRange(who + "scaling.f_center [N]", sc.f_center, -1e300, 1e300);
  systems::CheckParameterRange(who + "scaling.x_center [m]", sc.x_center, -1e300, 1e300);
  systems::CheckParameterRange(who + "scaling.xdot_center [m/s]", sc.xdot_center, -1e300, 1e300);
  inv_fs_ = 1.0 / sc.f_scale;
  inv_xs_ = 1.0 / sc.x_scale;
  inv_vs_ = 1.0 / sc.xdot_scale;

  bool any_level = false;
  for (const auto& l : network_.grid_levels) any_level = any_level || !l.empty();
  grid_ = any_level;
  if (grid_ == !network_.centres.empty())
    throw systems::ParameterError(
        who +
        "centres: give either grid_levels (all three dimensions) or a list of centres, "
        "not " +
        (grid_ ? "both" : "neither"));
  if (grid_) {
    for (int d = 0; d < 3; ++d) {
      const int n = static_cast<int>(network_.grid_levels[d].size());
      systems::CheckParameterRange(who + "number of grid_levels[" + std::to_string(d) + "]", n, 1,
                                   kMaxLevels);
      for (double v : network_.grid_levels[d])
        systems::CheckParameterRange(who + "grid_levels[" + std::to_string(d) + "] value", v,
                                     -1e300, 1e300);
    }
    if (network_.widths.size() != 1)
      throw systems::ParameterError(who + "widths: a grid takes exactly one common width, got " +
                                    std::to_string(network_.widths.size()));
  } else {
    for (size_t i = 0; i < network_.centres.size(); ++i)
      if (!network_.centres[i].allFinite())
        throw systems::ParameterError(who + "centres[" + std::to_string(i) + "] is not finite");
    if (network_.widths.size() != 1 && network_.widths.size() != network_.centres.size())
      throw systems::ParameterError(who + "widths: expected 1 or " +
                                    std::to_string(network_.centres.size()) + " values, got " +
                                    std::to_string(network_.widths.size()));
  }
  p_ = network_.num_gaussians();
  systems::CheckParameterRange(who + "number of Gaussian bases", p_, 1, kMaxBases);
  for (size_t i = 0; i < network_.widths.size(); ++i) {
    systems::CheckPositive(who + "widths[" + std::to_string(i) + "]", network_.widths[i]);
    inv_width2_.push_back(1.0 / (network_.widths[i] * network_.widths[i]));
  }
  if (!network_.initial_weights.empty() && static_cast<int>(network_.initial_weights.size()) != p_)
    throw systems::ParameterError(who + "initial_weights: expected " + std::to_string(p_) +
                                  " values (one per Gaussian), got " +
                                  std::to_string(network_.initial_weights.size()));
  for (size_t i = 0; i < network_.initial_weights.size(); ++i)
    systems::CheckParameterRange(who + "initial_weights[" + std::to_string(i) + "]",
                                 network_.initial_weights[i], -1e300, 1e300);

  gamma_ = DeclareNumericParameter("gamma", gamma, std::numeric_limits<double>::min(),
                                   internal::kMaxGain, "m/(N s)");
  epsilon_ = DeclareNumericParameter("epsilon", network_.epsilon, 0.0, internal::kMaxGain, "m");
  // The robust term −sgn(f) ε is in the estimate itself: ramped, so the estimate does not jump.
  DeclareParameterRamp(epsilon_, systems::kBumplessRampTime);
  f_ = DeclareInputPort<double>("f");
  x_ = DeclareInputPort<double>("x");
  xd_ = DeclareInputPort<double>("xdot");

  const int c = network_.constant_basis ? 1 : 0;
  num_weights_ = p_ + c;
  const int P = num_weights_;
  Eigen::VectorXd w0 = Eigen::VectorXd::Zero(P);
  if (c) w0[0] = initial.x_h_hat;
  for (int i = 0; i < static_cast<int>(network_.initial_weights.size()); ++i)
    w0[c + i] = network_.initial_weights[i];
  initial_weights_ = w0;
  Eigen::VectorXd s0(3 + P);
  s0 << initial.c_h_hat, initial.k1_hat, initial.k2_hat, w0;
  DeclareDiscreteState(
      s0, systems::JoinNames({{"c_h_hat", "k1_hat", "k2_hat"}, systems::IndexedNames("w", P)}));
  Eigen::VectorXd held(4 + P);
  held << 0.0, initial.c_h_hat, initial.k1_hat, initial.k2_hat, w0;
  DeclareCache(held);
  DeclarePeriodicDiscreteUpdate(period, 0.0, &RbfEstimator::Update);
  estimate_ = DeclareOutputPort<IntentionEstimate>("estimate", &RbfEstimator::CalcEstimate,
                                                   Feedthrough::None().TimeInvariant());
  weights_out_ = DeclareOutputPort<Eigen::VectorXd>("weights", &RbfEstimator::CalcWeights,
                                                    Feedthrough::None().TimeInvariant(),
                                                    Eigen::VectorXd::Zero(P));
}

void RbfEstimator::Update(const Context& ctx, std::span<double> s) const {
  const double f = EvalInput(ctx, f_), x = EvalInput(ctx, x_), xd = EvalInput(ctx, xd_);
  const double gamma = parameter(ctx, gamma_), eps = parameter(ctx, epsilon_);
  const int P = num_weights_;
  const int c = network_.constant_basis ? 1 : 0;
  std::span<double> held = mutable_cache(ctx);
  double* w = s.data() + 3;
  double basis[kMaxBases];
  EvaluateBasis(f, x, xd, basis);
  double acc = c ? w[0] : 0.0;
  for (int i = 0; i < p_; ++i) acc += w[c + i] * basis[i];
  held[0] = acc - SmoothSign(f, law_.boundary_layer) * eps;
  held[1] = s[0];  // ĉ_h, k̂1, k̂2 of tick k (pre-update)
  held[2] = s[1];
  held[3] = s[2];
  for (int i = 0; i < P; ++i) held[4 + i] = w[i];
  const double step = law_.RateStep(period_) * gamma * DeadZone(f, law_.dead_zone);
  if (law_.sigma != 0.0) {  // σ-modification: leak towards ŵ(0), on the pre-update weights
    const double leak = law_.sigma * period_;
    for (int i = 0; i < P; ++i) w[i] -= leak * (held[4 + i] - initial_weights_[i]);
  }
  for (int i = 0; i < p_; ++i) w[c + i] -= step * basis[i];
  if (c) w[0] -= step;
  StepAuxiliaryEstimates(period_, gamma, f, x, xd, law_, initial_aux_, s.data());
}

void RbfEstimator::CalcEstimate(const Context& ctx, IntentionEstimate* e) const {
  const auto held = cache(ctx);
  *e = {held[0], held[1], held[2], held[3]};
}

void RbfEstimator::CalcWeights(const Context& ctx, Eigen::VectorXd* y) const {
  const auto held = cache(ctx);
  for (int i = 0; i < num_weights_; ++i) (*y)[i] = held[4 + i];
}

void RbfEstimator::EvaluateBasis(double f, double x, double xdot, double* s) const {
  const RbfInputScaling& sc = network_.scaling;
  const double z[3] = {(f - sc.f_center) * inv_fs_, (x - sc.x_center) * inv_xs_,
                       (xdot - sc.xdot_center) * inv_vs_};
  if (grid_) {
    // s_i = exp(−‖z − μ_i‖²/η²) factorises over the three input dimensions.
    const double inv_w2 = inv_width2_[0];
    double e[3][kMaxLevels];
    for (int d = 0; d < 3; ++d) {
      const auto& levels = network_.grid_levels[d];
      for (size_t m = 0; m < levels.size(); ++m) {
        const double diff = z[d] - levels[m];
        e[d][m] = std::exp(-diff * diff * inv_w2);
      }
    }
    const size_t na = network_.grid_levels[0].size(), nb = network_.grid_levels[1].size(),
                 nc = network_.grid_levels[2].size();
    int i = 0;
    for (size_t a = 0; a < na; ++a)
      for (size_t b = 0; b < nb; ++b)
        for (size_t c = 0; c < nc; ++c) s[i++] = e[0][a] * e[1][b] * e[2][c];
    return;
  }
  const bool common = inv_width2_.size() == 1;
  for (int i = 0; i < p_; ++i) {
    const Eigen::Vector3d& mu = network_.centres[i];
    const double d0 = z[0] - mu[0], d1 = z[1] - mu[1], d2 = z[2] - mu[2];
    s[i] = std::exp(-(d0 * d0 + d1 * d1 + d2 * d2) * inv_width2_[common ? 0 : i]);
  }
}

}  // namespace forcesync::control
