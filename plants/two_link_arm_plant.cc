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

  joint_state_ = DeclareOutputPort<Eigen::Vector4d>(
      "joint_state",
      [this](const systems::Context& c, Eigen::Vector4d* y) { *y = continuous_state<4>(c); },
      systems::Feedthrough::None());
  tip_position_ = DeclareOutputPort<Eigen::Vector2d>(
      "tip_position",
      [this](const systems::Context& c, Eigen::Vector2d* X) {
        *X = simbody_ ? simbody_->ForwardKinematics(Positions(c))
                      : closed_form_.ForwardKinematicsOf(TrigOf(c));
      },
      systems::Feedthrough::None());
  tip_velocity_ = DeclareOutputPort<Eigen::Vector2d>(
      "tip_velocity",
      [this](const systems::Context& c, Eigen::Vector2d* Xdot) {
        *Xdot = simbody_ ? simbody_->TipVelocity(Positions(c), Rates(c))
                         : Eigen::Vector2d(closed_form_.JacobianOf(TrigOf(c)) * Rates(c));
      },
      systems::Feedthrough::None());
  jacobian_ = DeclareOutputPort<Eigen::Matrix2d>(
      "jacobian",
      [this](const systems::Context& c, Eigen::Matrix2d* J) {
        *J = simbody_ ? simbody_->Jacobian(Positions(c)) : closed_form_.JacobianOf(TrigOf(c));
      },
      systems::Feedthrough::None());
}

TwoLinkArmPlant::~TwoLinkArmPlant() = default;

Eigen::Vector2d TwoLinkArmPlant::Positions(const systems::Context& context) const {
  return continuous_state<4>(context).head<2>();
}

Eigen::Vector2d TwoLinkArmPlant::Rates(const systems::Context& context) const {
  return continuous_state<4>(context).tail<2>();
}

const TwoLinkArmModel::Trig& TwoLinkArmPlant::TrigOf(const systems::Context& context) const {
  const auto x = continuous_state<4>(context);
  if (x[0] != trig_q_[0] || x[1] != trig_q_[1]) {
    trig_q_ = x.head<2>();
    trig_ = TwoLinkArmModel::ComputeTrig(trig_q_);
  }
  return trig_;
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
               : closed_form_.ForwardDynamicsOf(TrigOf(context), qdot, tau, force);
  derivatives[0] = qdot[0];
  derivatives[1] = qdot[1];
  derivatives[2] = qddot[0];
  derivatives[3] = qddot[1];
}

}  // namespace forcesync::plants
