// Debian's libsimbody 3.7 is built without NDEBUG, and Simbody's headers change class layouts with
// NDEBUG (SimTK::CacheEntryInfo has debug-only members, StateImpl.h). A translation unit compiled
// with -DNDEBUG (any CMake Release build) then disagrees with the library about the layout of the
// State's internals and crashes in the first realizeTopology(), inside the inline
// ListOfDependents::notePrerequisiteChange that this file emits. So this one file is compiled as
// the library was: with assertions on. It must come before any include.
#undef NDEBUG

#include "plants/simbody_two_link_arm_model.h"

#include <concepts>
#include <utility>

// Simbody 3.7's headers do not compile as C++20: its index types (SimTK_DEFINE_UNIQUE_INDEX_TYPE)
// compare only with integers, through `operator int`, and C++20's reversed operator== candidates
// make `index == index` ambiguous (simbody/simbody#710, fixed upstream by #748 after 3.7). This
// exact-match operator==, found by argument-dependent lookup and declared before any Simbody
// header, resolves those comparisons the way C++17 did. It is constrained to the index types'
// signature and has internal linkage, so it cannot leak out of this file.
namespace SimTK {
template <class T>
requires requires(const T& index, int i) {
  { T::Invalid() } -> std::same_as<const T&>;
  { index.isValidExtended() } -> std::same_as<bool>;
  { T::isValidExtended(i) } -> std::same_as<bool>;
  { T::max_size() } -> std::same_as<int>;
  {static_cast<int>(index)};
}
static bool operator==(const T& a, const T& b) {
  return static_cast<int>(a) == static_cast<int>(b);
}
}  // namespace SimTK

#include <Simbody.h>

namespace forcesync::plants {
namespace {

// A link lying along its body frame's +X axis from the joint at the body origin; mass centre at
// `com_offset` along X, moment of inertia `inertia` about the mass centre about every axis (only
// the Z moment matters to a pin about Z).
SimTK::Body::Rigid MakeLink(double mass, double com_offset, double inertia) {
  const SimTK::Vec3 com(com_offset, 0, 0);
  const SimTK::Inertia about_origin = SimTK::Inertia(inertia).shiftFromMassCenter(com, mass);
  return SimTK::Body::Rigid(SimTK::MassProperties(mass, com, about_origin));
}

const TwoLinkArmParameters& Validated(const TwoLinkArmParameters& parameters) {
  parameters.Validate();
  return parameters;
}

}  // namespace

struct SimbodyTwoLinkArmModel::Impl {
  explicit Impl(const TwoLinkArmParameters& p)
      : parameters(Validated(p)),
        matter(system),
        forces(system),
        link1(matter.updGround(), SimTK::Transform(), MakeLink(p.m1, p.lc1, p.I1),
              SimTK::Transform()),
        link2(link1, SimTK::Transform(SimTK::Vec3(p.l1, 0, 0)), MakeLink(p.m2, p.lc2, p.I2),
              SimTK::Transform()),
        tip_station(p.l2, 0, 0),
        mobility_forces(2, 0.0),
        udot(2, 0.0),
        zero_udot(2, 0.0),
        residual(2, 0.0),
        bias(1, SimTK::Vec3(0)) {
    system.realizeTopology();
    state = system.getDefaultState();
    system.realize(state, SimTK::Stage::Model);
    body_forces.resize(matter.getNumBodies());
    body_forces.setToZero();
    link2_index = link2.getMobilizedBodyIndex();
    system.realize(state, SimTK::Stage::Dynamics);
  }

  // Writes q (and q̇) into the state only if they differ, so that a sequence of queries at the same
  // state realizes it once.
  void SetPositions(const Eigen::Vector2d& q) {
    const SimTK::Vector& current = state.getQ();
    if (current[0] != q[0] || current[1] != q[1]) {
      SimTK::Vector& Q = state.updQ();
      Q[0] = q[0];
      Q[1] = q[1];
    }
  }
  void SetState(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot) {
    SetPositions(q);
    const SimTK::Vector& current = state.getU();
    if (current[0] != qdot[0] || current[1] != qdot[1]) {
      SimTK::Vector& U = state.updU();
      U[0] = qdot[0];
      U[1] = qdot[1];
    }
  }

  TwoLinkArmParameters parameters;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::MobilizedBody::Pin link1;
  SimTK::MobilizedBody::Pin link2;
  SimTK::MobilizedBodyIndex link2_index;
  SimTK::Vec3 tip_station;
  SimTK::State state;
  SimTK::Vector mobility_forces;
  SimTK::Vector udot;
  SimTK::Vector zero_udot;
  SimTK::Vector residual;
  SimTK::Vector_<SimTK::SpatialVec> body_forces;
  SimTK::Vector_<SimTK::Vec3> bias;
};

SimbodyTwoLinkArmModel::SimbodyTwoLinkArmModel(const TwoLinkArmParameters& parameters)
    : impl_(std::make_unique<Impl>(parameters)) {}

SimbodyTwoLinkArmModel::~SimbodyTwoLinkArmModel() = default;

SimbodyTwoLinkArmModel::SimbodyTwoLinkArmModel(const SimbodyTwoLinkArmModel& other)
    : impl_(std::make_unique<Impl>(other.parameters())) {}

SimbodyTwoLinkArmModel& SimbodyTwoLinkArmModel::operator=(const SimbodyTwoLinkArmModel& other) {
  if (this != &other) {
    impl_ = std::make_unique<Impl>(other.parameters());
  }
  return *this;
}

SimbodyTwoLinkArmModel::SimbodyTwoLinkArmModel(SimbodyTwoLinkArmModel&&) noexcept = default;
SimbodyTwoLinkArmModel& SimbodyTwoLinkArmModel::operator=(SimbodyTwoLinkArmModel&&) noexcept =
    default;

const TwoLinkArmParameters& SimbodyTwoLinkArmModel::parameters() const { return impl_->parameters; }

Eigen::Vector2d SimbodyTwoLinkArmModel::ForwardDynamics(const Eigen::Vector2d& q,
                                                        const Eigen::Vector2d& qdot,
                                                        const Eigen::Vector2d& tau,
                                                        const Eigen::Vector2d& tip_force) const {
  // q̈ = M⁻¹ (f_applied − f_inertial), f_applied = τ + Jᵀ F, from two O(n) operators: the inverse
  // dynamics residual at q̈ = 0 (= f_inertial − f_applied, needs Stage::Velocity) and M⁻¹ times a
  // vector (articulated-body inertias, from the positions). Measured against the alternatives
  // (Simbody 3.7 as packaged by Debian, 2 links, per call):
  //   this                                                  ~4.0 µs, 16 operator-new calls
  //   realize(Dynamics) + calcAccelerationIgnoringConstraints ~4.9 µs,  7
  //   a Force::Custom carrying τ, F + realize(Acceleration)   ~5.5 µs,  2
  // Every one of them allocates inside Simbody (temporary SimTK::Vector handles in the compiled
  // library); realizing the state itself allocates nothing.
  Impl& s = *impl_;
  s.SetState(q, qdot);
  s.system.realize(s.state, SimTK::Stage::Velocity);
  s.mobility_forces[0] = tau[0];
  s.mobility_forces[1] = tau[1];
  s.body_forces.setToZero();
  s.matter.addInStationForce(s.state, s.link2_index, s.tip_station,
                             SimTK::Vec3(tip_force[0], tip_force[1], 0), s.body_forces);
  s.matter.calcResidualForceIgnoringConstraints(s.state, s.mobility_forces, s.body_forces,
                                                s.zero_udot, s.residual);
  s.residual.negateInPlace();
  s.matter.multiplyByMInv(s.state, s.residual, s.udot);
  return {s.udot[0], s.udot[1]};
}

Eigen::Vector2d SimbodyTwoLinkArmModel::ForwardKinematics(const Eigen::Vector2d& q) const {
  Impl& s = *impl_;
  s.SetPositions(q);
  s.system.realize(s.state, SimTK::Stage::Position);
  const SimTK::Vec3 X = s.link2.findStationLocationInGround(s.state, s.tip_station);
  return {X[0], X[1]};
}

Eigen::Vector2d SimbodyTwoLinkArmModel::TipVelocity(const Eigen::Vector2d& q,
                                                    const Eigen::Vector2d& qdot) const {
  Impl& s = *impl_;
  s.SetState(q, qdot);
  s.system.realize(s.state, SimTK::Stage::Velocity);
  const SimTK::Vec3 V = s.link2.findStationVelocityInGround(s.state, s.tip_station);
  return {V[0], V[1]};
}

Eigen::Matrix2d SimbodyTwoLinkArmModel::Jacobian(const Eigen::Vector2d& q) const {
  // Column i is the tip velocity per unit rate of pin i: zᵢ × (p_tip − oᵢ), with the pin axis zᵢ
  // and the joint location oᵢ (the body origin) of link i, all from the realized Simbody state.
  // This equals calcStationJacobian for pins, which allocates (11 operator-new calls per call)
  // where this does not.
  Impl& s = *impl_;
  s.SetPositions(q);
  s.system.realize(s.state, SimTK::Stage::Position);
  const SimTK::Vec3 tip = s.link2.findStationLocationInGround(s.state, s.tip_station);
  const SimTK::Vec3 column1 = SimTK::cross(s.link1.getBodyRotation(s.state).z().asVec3(),
                                           tip - s.link1.getBodyOriginLocation(s.state));
  const SimTK::Vec3 column2 = SimTK::cross(s.link2.getBodyRotation(s.state).z().asVec3(),
                                           tip - s.link2.getBodyOriginLocation(s.state));
  Eigen::Matrix2d J;
  J << column1[0], column2[0],  //
      column1[1], column2[1];
  return J;
}

Eigen::Vector2d SimbodyTwoLinkArmModel::JacobianDotTimesQdot(const Eigen::Vector2d& q,
                                                             const Eigen::Vector2d& qdot) const {
  Impl& s = *impl_;
  s.SetState(q, qdot);
  s.system.realize(s.state, SimTK::Stage::Velocity);
  const SimTK::MobilizedBodyIndex body = s.link2_index;
  const SimTK::ArrayViewConst_<SimTK::MobilizedBodyIndex> bodies(&body, &body + 1);
  const SimTK::ArrayViewConst_<SimTK::Vec3> stations(&s.tip_station, &s.tip_station + 1);
  s.matter.calcBiasForStationJacobian(s.state, bodies, stations, s.bias);
  return {s.bias[0][0], s.bias[0][1]};
}

}  // namespace forcesync::plants
