#include "hardware/world/two_link_kinematics.h"

#include <cmath>
#include <cstdio>

namespace forcesync::hardware::world {

Eigen::Vector2d TwoLinkKinematics::Tip(const Eigen::Vector2d& q) const {
  const double q12 = q[0] + q[1];
  return {l1_m * std::cos(q[0]) + l2_m * std::cos(q12),
          l1_m * std::sin(q[0]) + l2_m * std::sin(q12)};
}

Eigen::Vector2d TwoLinkKinematics::TipVelocity(const Eigen::Vector2d& q,
                                               const Eigen::Vector2d& qdot) const {
  const double q12 = q[0] + q[1];
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s12 = std::sin(q12), c12 = std::cos(q12);
  // J = [[−l1 s1 − l2 s12, −l2 s12], [l1 c1 + l2 c12, l2 c12]].
  return {-(l1_m * s1 + l2_m * s12) * qdot[0] - l2_m * s12 * qdot[1],
          (l1_m * c1 + l2_m * c12) * qdot[0] + l2_m * c12 * qdot[1]};
}

std::vector<std::string> Problems(const TwoLinkKinematics& k, const std::string& prefix) {
  std::vector<std::string> out;
  for (const auto& [name, v] : {std::pair{"l1", k.l1_m}, std::pair{"l2", k.l2_m}})
    if (!(std::isfinite(v) && v > 0)) {
      char text[32];
      std::snprintf(text, sizeof text, "%g", v);
      out.push_back(prefix + name + " = " + text +
                    " m is not allowed: a link length must be finite and > 0");
    }
  return out;
}

}  // namespace forcesync::hardware::world
