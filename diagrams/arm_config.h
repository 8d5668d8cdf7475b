#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <numbers>
#include <string>

#include "diagrams/rig_config.h"
#include "plants/two_link_arm_plant.h"

namespace forcesync::diagrams {

/// How the arm controller turns the shaped Cartesian reference into the joint reference.
enum class InverseKinematicsKind {
  kClosedForm,  ///< control::InverseKinematics: q_d = φ⁻¹(X_r) (the recipe)
  kIntegrated,  ///< control::IntegratedInverseKinematics: q_d = ∫ J⁻¹(q) Ẋ_r dt (Section 4)
};

/// The paper's simulated planar two-link arm (Section 5.1): everything one run of its loop needs
/// besides the shared settings (`loop`: the human, the impedance model, the laws, …, with the
/// paper's Section 5.1 values): the arm (links, backend, start pose), the intention's curves along
/// x, the inverse kinematics and the adaptive inner loop (6)-(8) with its robust variants.
/// Defaults: the paper's values and the discrete-time recipe of docs/controller_recipe.md
/// (controller sampled at 1 kHz). Units SI. Keys: `forcesync keys --rig arm`.
class ArmConfig final : public RigConfig {
 public:
  /// How far [rad] the start elbow angle must stay from the singular poses q2 = 0 and q2 = π.
  static constexpr double kStartPoseSingularityMargin = 0.01;

  ArmConfig();

  plants::TwoLinkArmPlantConfig arm;  ///< arm parameters, backend (Simbody default), start pose

  // Intention x_h(t) along x.
  double target = 0.25;                   ///< point-to-point x_h [m]
  double mean = 0.2;                      ///< periodic/arbitrary centre [m]
  double amplitude = 0.1;                 ///< periodic/arbitrary amplitude [m]
  double omega = std::numbers::pi / 2.0;  ///< periodic/arbitrary ω [rad/s] > 0

  InverseKinematicsKind ik_kind = InverseKinematicsKind::kClosedForm;

  // Inner loop (6)-(8).
  double alpha = 1.0;                                      ///< [1/s] > 0
  Eigen::Vector2d K = Eigen::Vector2d(5, 7.5);             ///< [N m s/rad] > 0
  Eigen::Vector3d Gamma = Eigen::Vector3d::Constant(0.5);  ///< ≥ 0
  /// σ-modification of the inner loop's (7) [1/s] ≥ 0 (robust.inner_sigma; 0 = off).
  double inner_sigma = 0.0;
  /// Projection of Υ̂ onto |Υ̂_i| ≤ max, > 0 (robust.inner_upsilon_max; inf = off).
  double inner_upsilon_max = std::numeric_limits<double>::infinity();

  /// rtol 1e-4, atol 1e-6, first step after each event 1e-3 s (one controller tick), rk4 step
  /// 1e-4 s.
  static systems::IntegratorSettings DefaultIntegratorSettings();

  std::string_view rig_name() const override { return "arm"; }
  std::unique_ptr<RigConfig> Clone() const override { return std::make_unique<ArmConfig>(*this); }
  std::unique_ptr<RigConfig> Defaults() const override { return std::make_unique<ArmConfig>(); }
  const config::KeyTable<RigConfig>& Keys() const override;
  InteractionUnits units() const override { return InteractionUnits::Cartesian(); }
  /// 15 s point-to-point, 20 s periodic, one period 2π/ω arbitrary.
  double EffectiveDuration() const override;
  std::string DurationSource() const override;
  std::string DurationKey() const override;
  /// 2π/ω.
  double IntentionPeriod() const override;
  std::string IntentionPeriodSource() const override;
  /// The tip's x at the start pose.
  double StartPosition() const override;
  IntentionSpec Intention() const override;
  bool ModifiedLaws() const override;

  /// The start-pose part of Validate(): non-singular, and the pose the closed-form IK returns for
  /// its own tip position.
  void ValidateStartPose() const;

 private:
  void ValidateRig() const override;
};

/// `config` as the arm's (std::invalid_argument if it is another rig's).
const ArmConfig& AsArm(const RigConfig& config);
ArmConfig& AsArm(RigConfig& config);

}  // namespace forcesync::diagrams
