#pragma once

#include <Eigen/Core>
#include <memory>

#include "plants/two_link_arm_parameters.h"

namespace forcesync::plants {

/// The planar two-link arm of TwoLinkArmModel built as a Simbody multibody system: a
/// SimTK::MultibodySystem with a SimbodyMatterSubsystem and an (empty) GeneralForceSubsystem, no
/// gravity (the arm moves in a horizontal plane), and two MobilizedBody::Pin joints about the
/// plane normal Z. Link i has mass mi, its centre of mass at lci along the link and the moment of
/// inertia Ii about the centre of mass about Z (the out-of-plane moments only matter for motions
/// the pins forbid). Joint coordinates, the tip and the tip force are those of TwoLinkArmModel:
/// - kinematics (1), (2): X = φ(q), Ẋ = J(q) q̇, from Simbody's station operators,
/// - dynamics (3), G = 0: M q̈ + C q̇ = τ + Jᵀ F, solved by Simbody's O(n) operators (the inverse
///   dynamics residual and M⁻¹ times a vector; τ as mobility forces, F as a station force at the
///   tip).
///
/// The SimTK::State lives inside the object and is allocated once, at construction; the query
/// functions write (q, q̇) into it only when they changed and realize it to the stage they need.
/// They are therefore logically const but NOT safe to call concurrently on one object (use one
/// object per thread). Kinematic queries allocate nothing; ForwardDynamics makes 16 small
/// allocations per call inside Simbody's compiled operators (no Simbody forward-dynamics path is
/// allocation-free, see the .cc). No Simbody header is included here (pimpl).
class SimbodyTwoLinkArmModel {
 public:
  /// Builds the multibody system. Throws std::invalid_argument if `parameters.Validate()` does.
  explicit SimbodyTwoLinkArmModel(const TwoLinkArmParameters& parameters = {});
  ~SimbodyTwoLinkArmModel();
  /// A copy builds its own Simbody system from the same parameters. A moved-from model may only be
  /// destroyed or assigned to.
  SimbodyTwoLinkArmModel(const SimbodyTwoLinkArmModel& other);
  SimbodyTwoLinkArmModel& operator=(const SimbodyTwoLinkArmModel& other);
  SimbodyTwoLinkArmModel(SimbodyTwoLinkArmModel&&) noexcept;
  SimbodyTwoLinkArmModel& operator=(SimbodyTwoLinkArmModel&&) noexcept;

  const TwoLinkArmParameters& parameters() const;

  /// Joint accelerations q̈ [rad/s²] solving (3) M q̈ + C q̇ = τ + Jᵀ F_tip for joint angles `q`
  /// [rad], rates `qdot` [rad/s], joint torques `tau` [N m] and the force `tip_force` [N] applied
  /// on the tip (base X, Y components).
  Eigen::Vector2d ForwardDynamics(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot,
                                  const Eigen::Vector2d& tau,
                                  const Eigen::Vector2d& tip_force) const;

  /// Tip position X = φ(q) [m] (1), from findStationLocationInGround.
  Eigen::Vector2d ForwardKinematics(const Eigen::Vector2d& q) const;

  /// Tip velocity Ẋ = J(q) q̇ [m/s] (2), from findStationVelocityInGround.
  Eigen::Vector2d TipVelocity(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot) const;

  /// Tip Jacobian J(q) [m/rad]: column i is zᵢ × (X − oᵢ) from Simbody's pin axes zᵢ, joint
  /// locations oᵢ and tip location X (equal to calcStationJacobian's X, Y rows, without its
  /// allocations).
  Eigen::Matrix2d Jacobian(const Eigen::Vector2d& q) const;

  /// J̇(q, q̇) q̇ [m/s²] (the X, Y components of calcBiasForStationJacobian).
  Eigen::Vector2d JacobianDotTimesQdot(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace forcesync::plants
