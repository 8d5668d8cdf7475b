#pragma once

#include <Eigen/Core>
#include <type_traits>

namespace forcesync::control {

/// The port type of an N-axis signal: `double` for one axis (the paper's case), an
/// Eigen::Matrix<double, N, 1> otherwise (Eigen::Vector2d for the planar case).
template <int N>
using AxisVector = std::conditional_t<N == 1, double, Eigen::Matrix<double, N, 1>>;

/// Component i of an AxisVector.
template <int N>
double AxisComponent(const AxisVector<N>& v, int i) {
  if constexpr (N == 1) {
    (void)i;
    return v;
  } else {
    return v[i];
  }
}

/// Mutable component i of an AxisVector.
template <int N>
double& AxisComponent(AxisVector<N>& v, int i) {
  if constexpr (N == 1) {
    (void)i;
    return v;
  } else {
    return v[i];
  }
}

}  // namespace forcesync::control
