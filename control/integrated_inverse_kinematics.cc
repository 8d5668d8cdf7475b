#include "control/integrated_inverse_kinematics.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

IntegratedInverseKinematics::IntegratedInverseKinematics(
    std::string name, const TwoLinkGeometry& geometry, const Eigen::Vector2d& initial_q_d,
    const IntegratedInverseKinematicsOptions& options)
    : LeafSystem(std::move(name)),
      kinematics_(geometry, "IntegratedInverseKinematics '" + this->name() + "': "),
      options_(options),
      period_(options.period) {
  const std::string who = "IntegratedInverseKinematics '" + this->name() + "': ";
  systems::CheckPositive(who + "period [s]", options.period);
  systems::CheckParameterRange(who + "min_abs_sin_q2", options.min_abs_sin_q2, 0.0, 0.999999);
  if (!initial_q_d.allFinite()) throw systems::ParameterError(who + "initial_q_d is not finite");
  V_ = DeclareInputPort<Eigen::Vector2d>("Xdot_r");
  A_ = DeclareInputPort<Eigen::Vector2d>("Xddot_r");
  q_in_ = DeclareInputPort<Eigen::Vector2d>("q");
  qd_in_ = DeclareInputPort<Eigen::Vector2d>("qdot");
  DeclareDiscreteState(initial_q_d, {"q_d[0]", "q_d[1]"});
  Eigen::VectorXd held = Eigen::VectorXd::Zero(7);
  held.head<2>() = initial_q_d;
  DeclareCache(held);
  DeclarePeriodicDiscreteUpdate(options.period, 0.0, &IntegratedInverseKinematics::Update);
  const auto out = Feedthrough::None().TimeInvariant();
  q_ = DeclareOutputPort<Eigen::Vector2d>("q_d", &IntegratedInverseKinematics::CalcQ, out);
  qd_ = DeclareOutputPort<Eigen::Vector2d>("qdot_d", &IntegratedInverseKinematics::CalcQdot, out);
  qdd_ =
      DeclareOutputPort<Eigen::Vector2d>("qddot_d", &IntegratedInverseKinematics::CalcQddot, out);
  bad_ = DeclareOutputPort<double>("singular_ticks",
                                   &IntegratedInverseKinematics::CalcSingularTicks, out);
}

void IntegratedInverseKinematics::Update(const Context& c, std::span<double> s) const {
  const Eigen::Vector2d& q = EvalInput(c, q_in_);
  const Eigen::Vector2d& w = EvalInput(c, qd_in_);
  std::span<double> held = mutable_cache(c);
  held[0] = s[0];  // outputs of tick k
  held[1] = s[1];
  if (!(std::abs(std::sin(q[1])) >= options_.min_abs_sin_q2)) {
    if (options_.singular == OutOfReachPolicy::kHoldLast) {
      held[2] = held[3] = held[4] = held[5] = 0.0;
      held[6] += 1.0;
      return;
    }
    std::ostringstream m;
    m.precision(10);
    m << "IntegratedInverseKinematics '" << path() << "': at t = " << c.time()
      << " s the Jacobian is singular at the measured q = (" << q[0] << ", " << q[1]
      << ") rad (|sin q2| = " << std::abs(std::sin(q[1])) << " < " << options_.min_abs_sin_q2
      << ")";
    throw std::domain_error(m.str());
  }
  // J and J̇ at the measured q, q̇: q̇_d = J⁻¹ Ẋ_r, q̈_d = J⁻¹ (Ẍ_r − J̇(q, q̇) q̇_d).
  const TwoLinkKinematics::Trig t = TwoLinkKinematics::TrigOf(q);
  const Eigen::Vector2d wd = kinematics_.JacobianInverseTimes(t, EvalInput(c, V_));
  const Eigen::Vector2d add = kinematics_.JacobianInverseTimes(
      t, EvalInput(c, A_) - kinematics_.JacobianDotTimes(t, w, wd));
  held[2] = wd[0];
  held[3] = wd[1];
  held[4] = add[0];
  held[5] = add[1];
  s[0] += period_ * wd[0];
  s[1] += period_ * wd[1];
}

void IntegratedInverseKinematics::CalcHeld(const Context& c, int begin, Eigen::Vector2d* y) const {
  const auto held = cache(c);
  *y = Eigen::Vector2d(held[begin], held[begin + 1]);
}

void IntegratedInverseKinematics::CalcSingularTicks(const Context& c, double* y) const {
  *y = cache(c)[6];
}

}  // namespace forcesync::control
