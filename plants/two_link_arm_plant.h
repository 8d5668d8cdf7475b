#pragma once

#include <Eigen/Core>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <string_view>

#include "plants/two_link_arm_model.h"
#include "plants/two_link_arm_parameters.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::plants {

class SimbodyTwoLinkArmModel;

/// Which model computes a TwoLinkArmPlant's dynamics and kinematics. Both solve the same equations
/// (they agree to ~1e-13); kClosedForm is about 150 times faster per evaluation.
enum class ArmBackend {
  kSimbody,     ///< SimbodyTwoLinkArmModel: the Simbody multibody system (the default).
  kClosedForm,  ///< TwoLinkArmModel: the analytic M(q), C(q, q̇) q̇, φ(q), J(q).
};

/// "simbody" / "closed-form".
std::string_view ToString(ArmBackend backend);
/// Parses "simbody" or "closed-form"; throws std::invalid_argument naming the allowed values.
ArmBackend ParseArmBackend(std::string_view name);

/// Construction settings of a TwoLinkArmPlant.
struct TwoLinkArmPlantConfig {
  /// Link masses, lengths, COM offsets and inertias (see TwoLinkArmParameters for the ranges).
  TwoLinkArmParameters parameters;
  ArmBackend backend = ArmBackend::kSimbody;
  /// Initial joint angles [rad] (finite): the paper's start pose, tip at X = (0.2, 0) m.
  Eigen::Vector2d initial_q{-std::numbers::pi / 3.0, 2.0 * std::numbers::pi / 3.0};
  /// Initial joint rates [rad/s] (finite).
  Eigen::Vector2d initial_qdot = Eigen::Vector2d::Zero();
};

/// The planar two-link arm of the paper's simulation study (Section 5.1) as a continuous block:
/// M(q) q̈ + C(q, q̇) q̇ = τ + Jᵀ(q) F (3) in a horizontal plane, tip X = φ(q) (1), Ẋ = J q̇ (2).
///
///                     ┌─────────────────┐
///   joint_torque τ ──▶│                 │──▶ joint_state (q1, q2, q̇1, q̇2)
///      tip_force F ──▶│ TwoLinkArmPlant │──▶ tip_position X
///                     │                 │──▶ tip_velocity Ẋ
///                     └─────────────────┘──▶ jacobian J
///
/// - Inputs: `joint_torque` τ, Eigen::Vector2d [N m]; `tip_force` F, Eigen::Vector2d [N]: the
///   force applied ON the end effector, base-frame X and Y components (with the paper's sign
///   convention the human's push along X is −f, docs/equations.md §1).
/// - Outputs: `joint_state` Eigen::Vector4d (q1 [rad], q2 [rad], q̇1 [rad/s], q̇2 [rad/s]);
///   `tip_position` X, Eigen::Vector2d [m]; `tip_velocity` Ẋ, Eigen::Vector2d [m/s];
///   `jacobian` J(q), Eigen::Matrix2d [m/rad]. None has direct feedthrough (all read the state).
/// - Continuous state: (q1, q2, q̇1, q̇2), initially TwoLinkArmPlantConfig::initial_q/qdot; set it
///   at run time with SetJointState() or Context::SetContinuousState.
/// - Parameters: structural (fixed at construction): TwoLinkArmParameters, refused with
///   systems::ParameterError naming the block, the parameter, the value and the allowed range.
/// - Cache (closed-form backend): sin/cos of q, X and Ẋ at the state they were computed at, so that
///   the outputs and the derivatives of one right-hand-side evaluation share one evaluation.
///
/// With the Simbody backend the block owns a SimTK::State that its calc functions update: one
/// plant must not be evaluated from two threads at once (build one diagram per thread).
class TwoLinkArmPlant final : public systems::LeafSystem {
 public:
  TwoLinkArmPlant(std::string name, const TwoLinkArmPlantConfig& config = {});
  ~TwoLinkArmPlant() override;

  const systems::InputPort<Eigen::Vector2d>& get_joint_torque_input() const {
    return joint_torque_;
  }
  const systems::InputPort<Eigen::Vector2d>& get_tip_force_input() const { return tip_force_; }
  const systems::OutputPort<Eigen::Vector4d>& get_joint_state_output() const {
    return joint_state_;
  }
  const systems::OutputPort<Eigen::Vector2d>& get_tip_position_output() const {
    return tip_position_;
  }
  const systems::OutputPort<Eigen::Vector2d>& get_tip_velocity_output() const {
    return tip_velocity_;
  }
  const systems::OutputPort<Eigen::Matrix2d>& get_jacobian_output() const { return jacobian_; }

  ArmBackend backend() const { return backend_; }
  const TwoLinkArmParameters& parameters() const { return closed_form_.parameters(); }
  /// The analytic model of the same arm (whatever the backend), e.g. for inverse kinematics.
  const TwoLinkArmModel& closed_form_model() const { return closed_form_; }

  /// Writes (q, q̇) into this block's slice of `context` (a context of this block's root).
  void SetJointState(systems::Context& context, const Eigen::Vector2d& q,
                     const Eigen::Vector2d& qdot) const;

  /// (q̇, q̈) with q̈ from (3) at the inputs τ, F.
  void DoCalcTimeDerivatives(const systems::Context& context,
                             std::span<double> derivatives) const override;

 private:
  // Closed-form backend: what the outputs and the derivatives of one state share, computed once
  // per continuous state (Context::continuous_state_serial()) into the block's cache in the
  // Context (a cache the framework owns and copies with the Context, not block state: one
  // Context's evaluations never touch another's). Layout: [serial | Trig | X | Ẋ].
  static constexpr int kCacheSerial = 0;
  static constexpr int kCacheTrig = 1;
  static constexpr int kCacheTipPosition = 7;
  static constexpr int kCacheTipVelocity = 9;
  static constexpr int kCacheSize = 11;
  /// The cache, brought up to date with the context's state (closed-form backend only).
  std::span<const double> StateCache(const systems::Context& context) const;
  [[gnu::noinline]] void UpdateStateCache(const systems::Context& context,
                                          std::span<double> cache) const;
  static TwoLinkArmModel::Trig TrigIn(std::span<const double> cache);

  void CalcJointState(const systems::Context& context, Eigen::Vector4d* x) const;
  void CalcTipPosition(const systems::Context& context, Eigen::Vector2d* X) const;
  void CalcTipVelocity(const systems::Context& context, Eigen::Vector2d* Xdot) const;
  void CalcJacobian(const systems::Context& context, Eigen::Matrix2d* J) const;
  Eigen::Vector2d Positions(const systems::Context& context) const;
  Eigen::Vector2d Rates(const systems::Context& context) const;

  ArmBackend backend_;
  TwoLinkArmModel closed_form_;
  std::unique_ptr<SimbodyTwoLinkArmModel> simbody_;  // null unless backend_ == kSimbody
  systems::InputPort<Eigen::Vector2d> joint_torque_;
  systems::InputPort<Eigen::Vector2d> tip_force_;
  systems::OutputPort<Eigen::Vector4d> joint_state_;
  systems::OutputPort<Eigen::Vector2d> tip_position_;
  systems::OutputPort<Eigen::Vector2d> tip_velocity_;
  systems::OutputPort<Eigen::Matrix2d> jacobian_;
};

}  // namespace forcesync::plants
