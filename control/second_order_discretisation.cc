#include "control/second_order_discretisation.h"

#include <Eigen/Core>
#include <cmath>

namespace forcesync::control {
namespace {

/// exp(A) for a 3×3 matrix: scaling and squaring, degree-18 Taylor polynomial (accurate to
/// rounding for the small ‖A‖ of the controller's filters).
Eigen::Matrix3d Expm3(const Eigen::Matrix3d& a) {
  const double norm = a.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  if (norm > 0.5) squarings = static_cast<int>(std::ceil(std::log2(norm / 0.5)));
  const Eigen::Matrix3d as = a / std::ldexp(1.0, squarings);
  Eigen::Matrix3d result = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d term = Eigen::Matrix3d::Identity();
  for (int i = 1; i <= 18; ++i) {
    term = term * as / static_cast<double>(i);
    result += term;
  }
  for (int i = 0; i < squarings; ++i) result = result * result;
  return result;
}

}  // namespace

SecondOrderStep DiscretiseSecondOrder(double a21, double a22, double b2, double dt) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m << 0.0, 1.0, 0.0, a21, a22, b2, 0.0, 0.0, 0.0;
  const Eigen::Matrix3d e = Expm3(m * dt);
  return {e(0, 0), e(0, 1), e(1, 0), e(1, 1), e(0, 2), e(1, 2)};
}

void CachedSecondOrderStep::Store(double key0, double key1, double key2,
                                  const SecondOrderStep& step, double* slot) {
  slot[0] = key0;
  slot[1] = key1;
  slot[2] = key2;
  slot[3] = step.p11;
  slot[4] = step.p12;
  slot[5] = step.p21;
  slot[6] = step.p22;
  slot[7] = step.g1;
  slot[8] = step.g2;
}

}  // namespace forcesync::control
