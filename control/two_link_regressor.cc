#include "control/two_link_regressor.h"

#include <cmath>

namespace forcesync::control {

void TwoLinkRegressor::Compute(const Eigen::Vector2d& a, const Eigen::Vector2d& v,
                               const Eigen::Vector2d& q, const Eigen::Vector2d& w,
                               Matrix* Y) const {
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  Matrix& y = *Y;
  y(0, 0) = a[0];
  y(0, 1) = 2.0 * c2 * a[0] + c2 * a[1] - s2 * w[1] * v[0] - s2 * (w[0] + w[1]) * v[1];
  y(0, 2) = a[1];
  y(1, 0) = 0.0;
  y(1, 1) = c2 * a[0] + s2 * w[0] * v[0];
  y(1, 2) = a[0] + a[1];
}

}  // namespace forcesync::control
