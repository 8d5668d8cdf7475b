#include "systems/control/inverse_kinematics.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

InverseKinematics::InverseKinematics(std::string name, const TwoLinkGeometry& geometry,
                                     const InverseKinematicsOptions& options)
    : LeafSystem(std::move(name)), geometry_(geometry), options_(options) {
  const std::string who = "InverseKinematics '" + this->name() + "': ";
  internal::CheckGeometry(who, geometry);
  systems::CheckPositive(who + "period [s]", options.period);
  systems::CheckParameterRange(who + "min_abs_sin_q2", options.min_abs_sin_q2, 0.0, 0.999999);
  X_ = DeclareInputPort<Eigen::Vector2d>("X_r");
  V_ = DeclareInputPort<Eigen::Vector2d>("Xdot_r");
  A_ = DeclareInputPort<Eigen::Vector2d>("Xddot_r");
  DeclareDiscreteState(Eigen::VectorXd::Zero(8));
  DeclarePeriodicDiscreteUpdate(options.period, 0.0, [this](const Context& c, std::span<double> s) {
    const Eigen::Vector2d& X = EvalInput(c, X_);
    Eigen::Vector2d q, qd, qdd;
    if (Solve(X, EvalInput(c, V_), EvalInput(c, A_), &q, &qd, &qdd)) {
      for (int i = 0; i < 2; ++i) {
        s[i] = q[i];
        s[2 + i] = qd[i];
        s[4 + i] = qdd[i];
      }
      s[7] = 1.0;
      return;
    }
    if (options_.out_of_reach == OutOfReachPolicy::kHoldLast && s[7] == 1.0) {
      s[2] = s[3] = s[4] = s[5] = 0.0;
      s[6] += 1.0;
      return;
    }
    const double l1 = geometry_.l1, l2 = geometry_.l2;
    std::ostringstream m;
    m.precision(10);
    m << "InverseKinematics '" << path() << "': at t = " << c.time() << " s the target X_r = ("
      << X[0] << ", " << X[1] << ") m, |X_r| = " << X.norm()
      << " m, is out of reach of the two-link arm (reachable: " << std::abs(l1 - l2)
      << " <= |X| <= " << l1 + l2 << " m, with |sin q2| >= " << options_.min_abs_sin_q2 << ")"
      << (options_.out_of_reach == OutOfReachPolicy::kHoldLast ? " and no earlier solution to hold"
                                                               : "");
    throw std::domain_error(m.str());
  });
  auto held = [this](int begin) {
    return [this, begin](const Context& c, Eigen::Vector2d* y) {
      const auto s = discrete_state(c);
      *y = Eigen::Vector2d(s[begin], s[begin + 1]);
    };
  };
  q_ = DeclareOutputPort<Eigen::Vector2d>("q_d", held(0), Feedthrough::None().TimeInvariant());
  qd_ = DeclareOutputPort<Eigen::Vector2d>("qdot_d", held(2), Feedthrough::None().TimeInvariant());
  qdd_ =
      DeclareOutputPort<Eigen::Vector2d>("qddot_d", held(4), Feedthrough::None().TimeInvariant());
  bad_ = DeclareOutputPort<double>(
      "unreachable_ticks", [this](const Context& c, double* y) { *y = discrete_state(c)[6]; },
      Feedthrough::None().TimeInvariant());
}

bool InverseKinematics::Solve(const Eigen::Vector2d& X, const Eigen::Vector2d& V,
                              const Eigen::Vector2d& A, Eigen::Vector2d* q, Eigen::Vector2d* qdot,
                              Eigen::Vector2d* qddot) const {
  const double l1 = geometry_.l1, l2 = geometry_.l2;
  const double xr = X[0], yr = X[1];
  const double cq2 = (xr * xr + yr * yr - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (!(cq2 >= -1.0 && cq2 <= 1.0)) return false;  // also refuses NaN
  const double sq = std::sqrt(1.0 - cq2 * cq2);
  if (!(sq >= options_.min_abs_sin_q2) || !V.allFinite() || !A.allFinite()) return false;
  const double qd2 =
      options_.elbow == ElbowBranch::kPositive ? std::atan2(sq, cq2) : std::atan2(-sq, cq2);
  const double qd1 = std::atan2(yr, xr) - std::atan2(l2 * std::sin(qd2), l1 + l2 * std::cos(qd2));
  const double ds1 = std::sin(qd1), dc1 = std::cos(qd1);
  const double ds12 = std::sin(qd1 + qd2), dc12 = std::cos(qd1 + qd2);
  const double dj11 = -l1 * ds1 - l2 * ds12, dj12 = -l2 * ds12;
  const double dj21 = l1 * dc1 + l2 * dc12, dj22 = l2 * dc12;
  const double inv_dj = 1.0 / (dj11 * dj22 - dj12 * dj21);
  const double wd1 = (dj22 * V[0] - dj12 * V[1]) * inv_dj;
  const double wd2 = (dj11 * V[1] - dj21 * V[0]) * inv_dj;
  const double w12 = wd1 + wd2;
  // J̇(q_d, q̇_d) q̇_d
  const double jdx = -l1 * dc1 * wd1 * wd1 - l2 * dc12 * w12 * w12;
  const double jdy = -l1 * ds1 * wd1 * wd1 - l2 * ds12 * w12 * w12;
  const double bx = A[0] - jdx, by = A[1] - jdy;
  *q = Eigen::Vector2d(qd1, qd2);
  *qdot = Eigen::Vector2d(wd1, wd2);
  *qddot = Eigen::Vector2d((dj22 * bx - dj12 * by) * inv_dj, (dj11 * by - dj21 * bx) * inv_dj);
  return true;
}

}  // namespace forcesync::control
