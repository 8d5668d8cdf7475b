#include "plants/two_link_arm_plant.h"

#include <sstream>
#include <stdexcept>
#include <utility>

#include "plants/simbody_two_link_arm_model.h"
#include "systems/framework/framework_error.h"

namespace forcesync::plants {
namespace {

std::string Label(const std::string& name) { return "TwoLinkArmPlant '" + name + "'"; }

// The parameters, or ParameterError naming the block (TwoLinkArmParameters::Validate names the
// parameter, the value and the range).
const TwoLinkArmParameters& CheckedParameters(const std::string& name,
                                              const TwoLinkArmParameters& parameters) {
  try {
    parameters.Validate();
  } catch (const std::invalid_argument& e) {
    throw systems::ParameterError(Label(name) + ": " + e.what());
  }
  return parameters;
}

void CheckFinite(const std::string& name, const char* what, const Eigen::Vector2d& value) {
  if (value.allFinite()) return;
  std::ostringstream message;
  message << Label(name) << ": " << what << " = (" << value[0] << ", " << value[1]
          << ") is not allowed; every component must be finite";
  throw systems::ParameterError(message.str());
}

}  // namespace

std::string_view ToString(ArmBackend backend) {
  switch (backend) {
    case ArmBackend::kSimbody:
      return "simbody";
    case ArmBackend::kClosedForm:
      return "closed-form";
  }
  return "unknown";
}

ArmBackend ParseArmBackend(std::string_view name) {
  if (name == "simbody") return ArmBackend::kSimbody;
  if (name == "closed-form") return ArmBackend::kClosedForm;
  throw std::invalid_argument("unknown arm backend '" + std::string(name) +
                              "'; allowed: simbody, closed-form");
}

TwoLinkArmPlant::TwoLinkArmPlant(std::string name, const TwoLinkArmPlantConfig& config)
    : LeafSystem(std::move(name)),
      backend_(config.backend),
      closed_form_(CheckedParameters(this->name(), config.parameters)) {
  CheckFinite(this->name(), "initial_q [rad]", config.initial_q);
  CheckFinite(this->name(), "initial_qdot [rad/s]", config.initial_qdot);
  if (backend_ != ArmBackend::kSimbody && backend_ != ArmBackend::kClosedForm) {
    throw systems::ParameterError(Label(this->name()) + ": backend " +
                                  std::to_string(static_cast<int>(backend_)) +
                                  " is not an ArmBackend; allowed: kSimbody, kClosedForm");
  }
  if (backend_ == ArmBackend::kSimbody) {
    simbody_ = std::make_unique<SimbodyTwoLinkArmModel>(config.parameters);
  }

  joint_torque_ = DeclareInputPort<Eigen::Vector2d>("joint_torque");
  tip_force_ = DeclareInputPort<Eigen::Vector2d>("tip_force");

  Eigen::Vector4d initial;
  initial << config.initial_q, config.initial_qdot;
  DeclareContinuousState(initial, {"q1", "q2", "qdot1", "qdot2"});

  if (!simbody_) {
    Eigen::VectorXd cache = Eigen::VectorXd::Zero(kCacheSize);
    cache[kCacheSerial] = -1.0;  // no serial: computed at the first evaluation
    DeclareCache(cache);
  }
  // Lambdas capturing `this` only: std::function stores them in place and inlines the call (a
  // member-function pointer would not fit its small-object buffer), which these ports, evaluated
  // in every right-hand side, notice.
  joint_state_ = DeclareOutputPort<Eigen::Vector4d>(
      "joint_state",
      [this](const systems::Context& c, Eigen::Vector4d* x) { CalcJointState(c, x); },
      systems::Feedthrough::None());
  tip_position_ = DeclareOutputPort<Eigen::Vector2d>(
      "tip_position",
      [this](const systems::Context& c, Eigen::Vector2d* X) { CalcTipPosition(c, X); },
      systems::Feedthrough::None());
  tip_velocity_ = DeclareOutputPort<Eigen::Vector2d>(
      "tip_velocity",
      [this](const systems::Context& c, Eigen::Vector2d* Xdot) { CalcTipVelocity(c, Xdot); },
      systems::Feedthrough::None());
  jacobian_ = DeclareOutputPort<Eigen::Matrix2d>(
      "jacobian", [this](const systems::Context& c, Eigen::Matrix2d* J) { CalcJacobian(c, J); },
      systems::Feedthrough::None());
}

TwoLinkArmPlant::~TwoLinkArmPlant() = default;

Eigen::Vector2d TwoLinkArmPlant::Positions(const systems::Context& context) const {
  return continuous_state<4>(context).head<2>();
}

Eigen::Vector2d TwoLinkArmPlant::Rates(const systems::Context& context) const {
  return continuous_state<4>(context).tail<2>();
}

std::span<const double> TwoLinkArmPlant::StateCache(const systems::Context& context) const {
  const std::span<double> cache = mutable_cache(context);
  if (cache[kCacheSerial] != context.continuous_state_serial()) {
    UpdateStateCache(context, cache);
  }
  return cache;
}

void TwoLinkArmPlant::UpdateStateCache(const systems::Context& context,
                                       std::span<double> cache) const {
  const auto x = continuous_state<4>(context);
  const TwoLinkArmModel::Trig t = TwoLinkArmModel::ComputeTrig(x.head<2>());
  const Eigen::Vector2d X = closed_form_.ForwardKinematicsOf(t);
  const Eigen::Vector2d Xdot = closed_form_.JacobianOf(t) * x.tail<2>();
  cache[kCacheSerial] = context.continuous_state_serial();
  double* trig = cache.data() + kCacheTrig;
  trig[0] = t.s1;
  trig[1] = t.c1;
  trig[2] = t.s2;
  trig[3] = t.c2;
  trig[4] = t.s12;
  trig[5] = t.c12;
  cache[kCacheTipPosition] = X[0];
  cache[kCacheTipPosition + 1] = X[1];
  cache[kCacheTipVelocity] = Xdot[0];
  cache[kCacheTipVelocity + 1] = Xdot[1];
}

TwoLinkArmModel::Trig TwoLinkArmPlant::TrigIn(std::span<const double> cache) {
  const double* t = cache.data() + kCacheTrig;
  return {t[0], t[1], t[2], t[3], t[4], t[5]};
}

void TwoLinkArmPlant::CalcJointState(const systems::Context& context, Eigen::Vector4d* x) const {
  *x = continuous_state<4>(context);
}

void TwoLinkArmPlant::CalcTipPosition(const systems::Context& context, Eigen::Vector2d* X) const {
  if (simbody_) {
    *X = simbody_->ForwardKinematics(Positions(context));
    return;
  }
  const std::span<const double> cache = StateCache(context);
  *X = {cache[kCacheTipPosition], cache[kCacheTipPosition + 1]};
}

void TwoLinkArmPlant::CalcTipVelocity(const systems::Context& context,
                                      Eigen::Vector2d* Xdot) const {
  if (simbody_) {
    *Xdot = simbody_->TipVelocity(Positions(context), Rates(context));
    return;
  }
  const std::span<const double> cache = StateCache(context);
  *Xdot = {cache[kCacheTipVelocity], cache[kCacheTipVelocity + 1]};
}

void TwoLinkArmPlant::CalcJacobian(const systems::Context& context, Eigen::Matrix2d* J) const {
  *J = simbody_ ? simbody_->Jacobian(Positions(context))
                : closed_form_.JacobianOf(TrigIn(StateCache(context)));
}

void TwoLinkArmPlant::SetJointState(systems::Context& context, const Eigen::Vector2d& q,
                                    const Eigen::Vector2d& qdot) const {
  Eigen::Vector4d x;
  x << q, qdot;
  context.SetContinuousState(*this, x);
}

void TwoLinkArmPlant::DoCalcTimeDerivatives(const systems::Context& context,
                                            std::span<double> derivatives) const {
  const Eigen::Vector2d q = Positions(context);
  const Eigen::Vector2d qdot = Rates(context);
  const Eigen::Vector2d& tau = EvalInput(context, joint_torque_);
  const Eigen::Vector2d& force = EvalInput(context, tip_force_);
  const Eigen::Vector2d qddot =
      simbody_ ? simbody_->ForwardDynamics(q, qdot, tau, force)
               : closed_form_.ForwardDynamicsOf(TrigIn(StateCache(context)), qdot, tau, force);
  derivatives[0] = qdot[0];
  derivatives[1] = qdot[1];
  derivatives[2] = qddot[0];
  derivatives[3] = qddot[1];
}

}  // namespace forcesync::plants
