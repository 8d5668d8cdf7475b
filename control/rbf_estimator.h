#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "control/intention_estimate.h"
#include "control/intention_law_options.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// The network input z = [(f − f_center)/f_scale, (x − x_center)/x_scale,
/// (ẋ − xdot_center)/xdot_scale] (dimensionless) of RbfEstimator. Scales finite and > 0, centres
/// finite.
struct RbfInputScaling {
  double f_center = 0.0, f_scale = 1.0;        ///< [N]
  double x_center = 0.0, x_scale = 1.0;        ///< [m]
  double xdot_center = 0.0, xdot_scale = 1.0;  ///< [m/s]
};

/// The structure of the RBF network of (21): p Gaussian bases s_i(z) = exp(−‖z − μ_i‖² / η_i²) on
/// the normalised input z, plus an optional constant basis s_0 = 1.
///
/// The centres are given either as a tensor grid (`grid_levels`: the levels of each of the three
/// input dimensions; the centres are their Cartesian product, f-major: i = (a·n_x + b)·n_xdot + c
/// for μ = (levels[0][a], levels[1][b], levels[2][c])), with one common width `widths[0]`,
/// evaluated factorised (3 + … exponentials instead of p), or as a list (`centres`, with `widths`
/// holding one width for all or one per centre). Exactly one of the two must be given.
/// At most RbfEstimator::kMaxBases bases; widths finite and > 0; ε ≥ 0 [m].
struct RbfNetwork {
  RbfInputScaling scaling;
  std::array<std::vector<double>, 3> grid_levels;
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> widths;
  double epsilon = 0.0;  ///< ε [m] of the robust term −sgn(f) ε of (21) (numeric parameter)
  bool constant_basis = false;  ///< add s_0 = 1 (its initial weight is the initial x̂_h)
  /// Initial weights ŵ_i(0) of the Gaussians (empty: all 0; else one per basis).
  std::vector<double> initial_weights;

  /// Number of Gaussian bases p (without the constant basis).
  int num_gaussians() const;

  /// The recipe's network (docs/controller_recipe.md §4 stage 2): z = [f/5 N, (x − 0.2 m)/0.1 m,
  /// ẋ/0.5 m/s], grid {−1, 0, 1}³ (27 bases), η = 2, constant basis, ε = 1e-4 m, ŵ_i(0) = 0.
  static RbfNetwork Recipe();
};

/// Intention estimator for an arbitrary continuous intention, the RBF-network law (21):
///
///     x̂_h = Σ_i ŵ_i s_i(z) − sgn(f) ε,   dŵ_i/dt = −γ s_i(z) f,   z from [f, x, ẋ],
///
/// with ĉ_h, k̂1, k̂2 updated by (18) as in AdaptiveEstimator. Discrete at the controller period
/// dt (default 1 ms, offset 0), recipe §3 and §4 stage 2: at tick k, z_k from the samples,
///
///     output  x̂_{h,k} = ŵ_{0,k} + Σ_i ŵ_{i,k} s_i(z_k) − sgn(f_k) ε   (algebraic in the samples),
///     update  ŵ_{i,k+1} = ŵ_{i,k} − dt γ s_i(z_k) f_k   (i = 0..p; s_0 = 1 if present).
///
///           ┌──────────────┐
///   f ─────▶│              │──▶ estimate   IntentionEstimate (x̂_h [m], ĉ_h [s], k̂1 [-], k̂2 [s])
///   x ─────▶│ RbfEstimator │
///   xdot ──▶│     (21)     │──▶ weights    Eigen::VectorXd (P) [m]: [ŵ_0 (constant basis, if
///           └──────────────┘               any), ŵ_1..ŵ_p] of tick k (pre-update)
///
/// Inputs: f double [N], x double [m], xdot double [m/s] (sampled; MeasurementSampler). Outputs
/// are computed at the tick and held (Feedthrough::None().TimeInvariant()).
/// Parameters: numeric "gamma" γ in (0, 1e12], "epsilon" ε [m] in [0, 1e12]; structural: the
/// network, the initial estimate (initial.x_h_hat is ŵ_0(0) with a constant basis — the recipe's
/// x_start — and is ignored without one; the initial ĉ_h, k̂1, k̂2), period dt > 0 [s], and the law
/// options (IntentionLawOptions; off by default = the paper's law bit for bit): the boundary layer
/// replaces sgn(f) ε by sat(f/φ) ε, the dead zone acts on the f of the weight and (18) updates, σ
/// leaks every weight towards its initial value.
/// Discrete state (3 + P), P = p + constant basis: "c_h_hat", "k1_hat", "k2_hat", then the
/// weights "w[0]".."w[P−1]" (w[0] the constant basis' weight, if any), all for the next tick.
/// Cache (4 + P): the estimate and the weights of the last tick, which the outputs hold.
class RbfEstimator final : public systems::LeafSystem {
 public:
  static constexpr int kMaxBases = 1024;
  static constexpr int kMaxLevels = 64;

  RbfEstimator(std::string name, double gamma, RbfNetwork network, const IntentionEstimate& initial,
               double period = 1e-3, const IntentionLawOptions& law = {});

  const systems::InputPort<double>& get_force_input() const { return f_; }
  const systems::InputPort<double>& get_x_input() const { return x_; }
  const systems::InputPort<double>& get_xdot_input() const { return xd_; }
  const systems::OutputPort<IntentionEstimate>& get_estimate_output() const { return estimate_; }
  const systems::OutputPort<Eigen::VectorXd>& get_weights_output() const { return weights_out_; }
  const RbfNetwork& network() const { return network_; }
  /// P, the number of weights (Gaussians plus the constant basis).
  int num_weights() const { return num_weights_; }
  double period() const { return period_; }
  const IntentionLawOptions& law() const { return law_; }

  /// Writes the Gaussian basis values s_1..s_p at the sample (f, x, ẋ) into `s` (p values), as the
  /// update does. For tests and analysis.
  void EvaluateBasis(double f, double x, double xdot, double* s) const;

 private:
  void Update(const systems::Context& context, std::span<double> state) const;
  void CalcEstimate(const systems::Context& context, IntentionEstimate* estimate) const;
  void CalcWeights(const systems::Context& context, Eigen::VectorXd* weights) const;

  RbfNetwork network_;
  double period_;
  IntentionLawOptions law_;
  double initial_aux_[3];
  Eigen::VectorXd initial_weights_;  // ŵ(0), P values (the leak's target)
  int p_ = 0;
  int num_weights_ = 0;
  bool grid_ = false;
  double inv_fs_, inv_xs_, inv_vs_;
  std::vector<double> inv_width2_;  // 1/η_i² (one, for a grid)
  int gamma_, epsilon_;
  systems::InputPort<double> f_, x_, xd_;
  systems::OutputPort<IntentionEstimate> estimate_;
  systems::OutputPort<Eigen::VectorXd> weights_out_;
};

}  // namespace forcesync::control
