#include "control/inverse_kinematics.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

InverseKinematics::InverseKinematics(std::string name, const TwoLinkGeometry& geometry,
                                     const InverseKinematicsOptions& options)
    : LeafSystem(std::move(name)),
      kinematics_(geometry, "InverseKinematics '" + this->name() + "': "),
      options_(options) {
  const std::string who = "InverseKinematics '" + this->name() + "': ";
  systems::CheckPositive(who + "period [s]", options.period);
  systems::CheckParameterRange(who + "min_abs_sin_q2", options.min_abs_sin_q2, 0.0, 0.999999);
  X_ = DeclareInputPort<Eigen::Vector2d>("X_r");
  V_ = DeclareInputPort<Eigen::Vector2d>("Xdot_r");
  A_ = DeclareInputPort<Eigen::Vector2d>("Xddot_r");
  if (options_.out_of_reach == OutOfReachPolicy::kHoldLast)
    DeclareDiscreteState(Eigen::VectorXd::Zero(3), {"last_q_d[0]", "last_q_d[1]", "has_solution"});
  DeclareCache(Eigen::VectorXd::Zero(7));
  DeclarePeriodicDiscreteUpdate(options.period, 0.0, &InverseKinematics::Update);
  const auto held = Feedthrough::None().TimeInvariant();
  q_ = DeclareOutputPort<Eigen::Vector2d>("q_d", &InverseKinematics::CalcQ, held);
  qd_ = DeclareOutputPort<Eigen::Vector2d>("qdot_d", &InverseKinematics::CalcQdot, held);
  qdd_ = DeclareOutputPort<Eigen::Vector2d>("qddot_d", &InverseKinematics::CalcQddot, held);
  bad_ = DeclareOutputPort<double>("unreachable_ticks", &InverseKinematics::CalcUnreachableTicks,
                                   held);
}

void InverseKinematics::Update(const Context& c, std::span<double> s) const {
  const Eigen::Vector2d& X = EvalInput(c, X_);
  std::span<double> held = mutable_cache(c);
  Eigen::Vector2d q, qd, qdd;
  const bool hold = options_.out_of_reach == OutOfReachPolicy::kHoldLast;
  if (Solve(X, EvalInput(c, V_), EvalInput(c, A_), &q, &qd, &qdd)) {
    for (int i = 0; i < 2; ++i) {
      held[i] = q[i];
      held[2 + i] = qd[i];
      held[4 + i] = qdd[i];
    }
    if (hold) {
      s[0] = q[0];
      s[1] = q[1];
      s[2] = 1.0;
    }
    return;
  }
  if (hold && s[2] == 1.0) {
    held[0] = s[0];
    held[1] = s[1];
    held[2] = held[3] = held[4] = held[5] = 0.0;
    held[6] += 1.0;
    return;
  }
  const double l1 = kinematics_.geometry().l1, l2 = kinematics_.geometry().l2;
  std::ostringstream m;
  m.precision(10);
  m << "InverseKinematics '" << path() << "': at t = " << c.time() << " s the target X_r = ("
    << X[0] << ", " << X[1] << ") m, |X_r| = " << X.norm()
    << " m, is out of reach of the two-link arm (reachable: " << std::abs(l1 - l2)
    << " <= |X| <= " << l1 + l2 << " m, with |sin q2| >= " << options_.min_abs_sin_q2 << ")"
    << (hold ? " and no earlier solution to hold" : "");
  throw std::domain_error(m.str());
}

void InverseKinematics::CalcHeld(const Context& c, int begin, Eigen::Vector2d* y) const {
  const auto held = cache(c);
  *y = Eigen::Vector2d(held[begin], held[begin + 1]);
}

void InverseKinematics::CalcUnreachableTicks(const Context& c, double* y) const {
  *y = cache(c)[6];
}

bool InverseKinematics::Solve(const Eigen::Vector2d& X, const Eigen::Vector2d& V,
                              const Eigen::Vector2d& A, Eigen::Vector2d* q, Eigen::Vector2d* qdot,
                              Eigen::Vector2d* qddot) const {
  Eigen::Vector2d qd;
  if (!V.allFinite() || !A.allFinite() ||
      !kinematics_.InverseKinematics(X, options_.elbow, options_.min_abs_sin_q2, &qd))
    return false;
  // J at the desired angles: q̇_d = J⁻¹ Ẋ_r, q̈_d = J⁻¹ (Ẍ_r − J̇(q_d, q̇_d) q̇_d).
  const TwoLinkKinematics::Trig t = TwoLinkKinematics::TrigOf(qd);
  const Eigen::Vector2d wd = kinematics_.JacobianInverseTimes(t, V);
  const Eigen::Vector2d b = A - kinematics_.JacobianDotTimes(t, wd, wd);
  *q = qd;
  *qdot = wd;
  *qddot = kinematics_.JacobianInverseTimes(t, b);
  return true;
}

}  // namespace forcesync::control
