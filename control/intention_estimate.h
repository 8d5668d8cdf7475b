#pragma once

#include <string>

#include "systems/framework/port_traits.h"

namespace forcesync::control {

/// The estimates an intention estimator hands to RestPosition (15)-(16), as one port value:
/// - x_h_hat [m]   x̂_h, the estimate of the human's motion intention x_h,
/// - c_h_hat [s]   ĉ_h, the estimate of c_h/k_h,
/// - k1_hat  [-]   k̂1, the estimate of k1/k_h,
/// - k2_hat  [s]   k̂2, the estimate of k2/k_h.
/// Logged as four columns "<port>.x_h_hat", ".c_h_hat", ".k1_hat", ".k2_hat".
struct IntentionEstimate {
  double x_h_hat = 0.0;
  double c_h_hat = 0.0;
  double k1_hat = 0.0;
  double k2_hat = 0.0;
};

/// sgn with sgn(0) = 0 (docs/controller_recipe.md §3).
inline double Sgn(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

/// One forward-Euler step of the ĉ_h, k̂1, k̂2 laws of (18), shared by the three estimators
/// (recipe §4 stage 2): with g = dt·γ,
///   ĉ_h ← ĉ_h − g ẋ f,   k̂1 ← k̂1 − g sgn(x f) x f,   k̂2 ← k̂2 − g sgn(ẋ f) ẋ f.
/// `e` points at the three values (ĉ_h, k̂1, k̂2) in a block's discrete state.
inline void StepAuxiliaryEstimates(double dt_gamma, double f, double x, double xdot, double* e) {
  e[0] -= dt_gamma * xdot * f;
  e[1] -= dt_gamma * Sgn(x * f) * x * f;
  e[2] -= dt_gamma * Sgn(xdot * f) * xdot * f;
}

}  // namespace forcesync::control

namespace forcesync::systems {

template <>
struct PortTraits<control::IntentionEstimate> {
  static int Size(const control::IntentionEstimate&) { return 4; }
  static void Flatten(const control::IntentionEstimate& e, double* out) {
    out[0] = e.x_h_hat;
    out[1] = e.c_h_hat;
    out[2] = e.k1_hat;
    out[3] = e.k2_hat;
  }
  static std::string ComponentName(int i) {
    switch (i) {
      case 0:
        return "x_h_hat";
      case 1:
        return "c_h_hat";
      case 2:
        return "k1_hat";
      default:
        return "k2_hat";
    }
  }
};

}  // namespace forcesync::systems
