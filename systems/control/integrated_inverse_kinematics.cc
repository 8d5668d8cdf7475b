#include "systems/control/integrated_inverse_kinematics.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

IntegratedInverseKinematics::IntegratedInverseKinematics(
    std::string name, const TwoLinkGeometry& geometry, const Eigen::Vector2d& initial_q_d,
    const IntegratedInverseKinematicsOptions& options)
    : LeafSystem(std::move(name)), geometry_(geometry), options_(options), period_(options.period) {
  const std::string who = "IntegratedInverseKinematics '" + this->name() + "': ";
  internal::CheckGeometry(who, geometry);
  systems::CheckPositive(who + "period [s]", options.period);
  systems::CheckParameterRange(who + "min_abs_sin_q2", options.min_abs_sin_q2, 0.0, 0.999999);
  if (!initial_q_d.allFinite()) throw systems::ParameterError(who + "initial_q_d is not finite");
  V_ = DeclareInputPort<Eigen::Vector2d>("Xdot_r");
  A_ = DeclareInputPort<Eigen::Vector2d>("Xddot_r");
  q_in_ = DeclareInputPort<Eigen::Vector2d>("q");
  qd_in_ = DeclareInputPort<Eigen::Vector2d>("qdot");
  Eigen::VectorXd s0 = Eigen::VectorXd::Zero(9);
  s0.head<2>() = initial_q_d;
  s0.segment<2>(2) = initial_q_d;
  DeclareDiscreteState(s0);
  DeclarePeriodicDiscreteUpdate(options.period, 0.0, [this](const Context& c, std::span<double> s) {
    const Eigen::Vector2d& V = EvalInput(c, V_);
    const Eigen::Vector2d& A = EvalInput(c, A_);
    const Eigen::Vector2d& q = EvalInput(c, q_in_);
    const Eigen::Vector2d& w = EvalInput(c, qd_in_);
    const double l1 = geometry_.l1, l2 = geometry_.l2;
    const double s1 = std::sin(q[0]), c1 = std::cos(q[0]);
    const double s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
    if (!(std::abs(std::sin(q[1])) >= options_.min_abs_sin_q2)) {
      if (options_.singular == OutOfReachPolicy::kHoldLast) {
        s[2] = s[0];
        s[3] = s[1];
        s[4] = s[5] = s[6] = s[7] = 0.0;
        s[8] += 1.0;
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
    const double j11 = -l1 * s1 - l2 * s12, j12 = -l2 * s12;
    const double j21 = l1 * c1 + l2 * c12, j22 = l2 * c12;
    const double inv_det = 1.0 / (j11 * j22 - j12 * j21);
    const double wd1 = (j22 * V[0] - j12 * V[1]) * inv_det;
    const double wd2 = (j11 * V[1] - j21 * V[0]) * inv_det;
    // J̇(q, q̇) q̇_d, J̇ along the measured motion.
    const double w12 = w[0] + w[1];
    const double jd11 = -l1 * c1 * w[0] - l2 * c12 * w12, jd12 = -l2 * c12 * w12;
    const double jd21 = -l1 * s1 * w[0] - l2 * s12 * w12, jd22 = -l2 * s12 * w12;
    const double bx = A[0] - (jd11 * wd1 + jd12 * wd2);
    const double by = A[1] - (jd21 * wd1 + jd22 * wd2);
    s[2] = s[0];  // outputs of tick k
    s[3] = s[1];
    s[4] = wd1;
    s[5] = wd2;
    s[6] = (j22 * bx - j12 * by) * inv_det;
    s[7] = (j11 * by - j21 * bx) * inv_det;
    s[0] += period_ * wd1;
    s[1] += period_ * wd2;
  });
  auto held = [this](int begin) {
    return [this, begin](const Context& c, Eigen::Vector2d* y) {
      const auto s = discrete_state(c);
      *y = Eigen::Vector2d(s[begin], s[begin + 1]);
    };
  };
  q_ = DeclareOutputPort<Eigen::Vector2d>("q_d", held(2), Feedthrough::None().TimeInvariant());
  qd_ = DeclareOutputPort<Eigen::Vector2d>("qdot_d", held(4), Feedthrough::None().TimeInvariant());
  qdd_ =
      DeclareOutputPort<Eigen::Vector2d>("qddot_d", held(6), Feedthrough::None().TimeInvariant());
  bad_ = DeclareOutputPort<double>(
      "singular_ticks", [this](const Context& c, double* y) { *y = discrete_state(c)[8]; },
      Feedthrough::None().TimeInvariant());
}

}  // namespace forcesync::control
