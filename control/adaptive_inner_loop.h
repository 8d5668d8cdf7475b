#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>

#include "control/regressor.h"
#include "control/two_link_kinematics.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// Gains and settings of AdaptiveInnerLoop (the recipe's values as defaults).
struct AdaptiveInnerLoopOptions {
  double alpha = 1.0;                           ///< α [1/s], > 0
  Eigen::Vector2d K = Eigen::Vector2d(5, 7.5);  ///< K = diag(K1, K2) [N m s/rad], > 0
  /// Γ = diag(Γ1..ΓP), ≥ 0 (0 freezes that parameter); empty: 0.5 for every parameter (the paper).
  Eigen::VectorXd Gamma = Eigen::VectorXd();
  /// Υ̂(0), finite; empty: 0 (the recipe).
  Eigen::VectorXd initial_upsilon = Eigen::VectorXd();
  /// Add J(q)ᵀ F_meas to u, cancelling the human's push −F on the plant (recipe §4 stage 6).
  bool compensate_force = true;
  double period = 1e-3;  ///< controller period dt [s], > 0
  /// σ-modification of (7) [1/s], ≥ 0: dΥ̂/dt = Γ Yᵀ r − σ (Υ̂ − Υ̂(0)), a leak towards the initial
  /// estimate that bounds Υ̂ under persistent disturbance (docs/stability_analysis.md, "Robust
  /// variants of the laws"). 0 = the paper's law (7), bit for bit.
  double sigma = 0.0;
  /// Projection of (7) onto the box |Υ̂_i| ≤ upsilon_max after each update, > 0; +inf = off.
  double upsilon_max = std::numeric_limits<double>::infinity();
};

/// Slotine–Li adaptive joint-space tracking (6)-(8) with compensation of the measured human force,
/// discrete at the controller period dt (default 1 ms, offset 0), docs/controller_recipe.md §4
/// stage 6. At tick k, from the joint reference (q_d, q̇_d, q̈_d) and the samples q_k, q̇_k, F_k:
///
///     e = q_d − q,  ė = q̇_d − q̇,  q̇_r = q̇_d + α e,  q̈_r = q̈_d + α ė,  r = ė + α e,
///     u_k = Y(q̈_r, q̇_r, q_k, q̇_k) Υ̂_k + K r + J(q_k)ᵀ F_k,       (6)
///     Υ̂_{k+1} = Υ̂_k + dt Γ Yᵀ r                                     (7), forward Euler,
///
/// u_k stored in the discrete state and held (ZOH) over [t_k, t_{k+1}). Sign (docs/equations.md
/// §1): F is the interaction force in the paper's sign (MeasurementSampler's "F" = (f, 0)); the
/// human pushes the plant with −F, so +Jᵀ F cancels it.
///
///             ┌───────────────────┐
///   q_d ─────▶│                   │──▶ u             Vector2d [N m]   joint torques, held
///   qdot_d ──▶│                   │──▶ upsilon_hat   Eigen::VectorXd (P) Υ̂_k used at this tick
///   qddot_d ─▶│ AdaptiveInnerLoop │──▶ e             Vector2d [rad]   q_d − q at this tick
///   q ───────▶│      (6)-(8)      │
///   qdot ────▶│                   │
///   F ───────▶│                   │
///             └───────────────────┘
/// Inputs: q_d [rad], qdot_d [rad/s], qddot_d [rad/s²] (InverseKinematics), q [rad], qdot [rad/s],
/// F [N] (MeasurementSampler), all Vector2d. Outputs show the discrete state (no feedthrough,
/// TimeInvariant).
/// Parameters: numeric "alpha" in (0, 1e12], "K1", "K2" in (0, 1e12], "Gamma1".."GammaP" in
/// [0, 1e12]; structural: the regressor (P = its num_parameters()), the link lengths for J(q)
/// (> 0 [m]), Υ̂(0), compensate_force, period, sigma, upsilon_max.
/// Discrete state (P): Υ̂ ("upsilon_hat[i]"), the estimate for the next tick.
/// Cache (4 + P): the outputs of the last tick, held: u (2), e (2), Υ̂_k (P).
class AdaptiveInnerLoop final : public systems::LeafSystem {
 public:
  /// Refuses a null regressor, P out of [1, Regressor::kMaxParameters], sizes of Gamma or
  /// initial_upsilon other than P, and out-of-range values (systems::ParameterError).
  AdaptiveInnerLoop(std::string name, std::shared_ptr<const Regressor> regressor,
                    const TwoLinkGeometry& geometry, AdaptiveInnerLoopOptions options = {});

  const systems::InputPort<Eigen::Vector2d>& get_q_desired_input() const { return qd_; }
  const systems::InputPort<Eigen::Vector2d>& get_qdot_desired_input() const { return wd_; }
  const systems::InputPort<Eigen::Vector2d>& get_qddot_desired_input() const { return ad_; }
  const systems::InputPort<Eigen::Vector2d>& get_q_input() const { return q_; }
  const systems::InputPort<Eigen::Vector2d>& get_qdot_input() const { return w_; }
  const systems::InputPort<Eigen::Vector2d>& get_force_input() const { return F_; }
  const systems::OutputPort<Eigen::Vector2d>& get_torque_output() const { return u_; }
  const systems::OutputPort<Eigen::VectorXd>& get_parameter_estimate_output() const { return ups_; }
  const systems::OutputPort<Eigen::Vector2d>& get_error_output() const { return e_; }
  int num_parameters() const { return P_; }
  const Regressor& regressor() const { return *regressor_; }

 private:
  void Update(const systems::Context& context, std::span<double> upsilon) const;
  void CalcTorque(const systems::Context& context, Eigen::Vector2d* u) const;
  void CalcError(const systems::Context& context, Eigen::Vector2d* e) const;
  void CalcParameterEstimate(const systems::Context& context, Eigen::VectorXd* upsilon) const;

  std::shared_ptr<const Regressor> regressor_;
  TwoLinkKinematics kinematics_;
  bool compensate_;
  double period_;
  double sigma_;
  double upsilon_max_;
  Eigen::VectorXd upsilon0_;
  int P_ = 0;
  int alpha_, K_[2];
  int gamma_[Regressor::kMaxParameters];
  systems::InputPort<Eigen::Vector2d> qd_, wd_, ad_, q_, w_, F_;
  systems::OutputPort<Eigen::Vector2d> u_, e_;
  systems::OutputPort<Eigen::VectorXd> ups_;
};

}  // namespace forcesync::control
