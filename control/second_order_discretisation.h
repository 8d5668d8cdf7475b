#pragma once

namespace forcesync::control {

/// One step of the exact zero-order-hold discretisation of the single-input linear system
///
///     d/dt [w; v] = [0 1; a21 a22] [w; v] + [0; b2] u,     u held over the step,
///
/// i.e. [w; v]_{k+1} = Φ [w; v]_k + Γ u_k with [Φ Γ; 0 1] = expm([[0, 1, 0], [a21, a22, b2],
/// [0, 0, 0]] · dt). Used by ImpedanceFilter (12) (a21 = −g_d/m_d, a22 = −c_d/m_d, b2 = 1/m_d) and
/// ReferenceShaper (a21 = −ω_n², a22 = −2ω_n, b2 = ω_n²); docs/controller_recipe.md §4 stages 1, 4.
struct SecondOrderStep {
  double p11 = 1, p12 = 0, p21 = 0, p22 = 1;  ///< Φ
  double g1 = 0, g2 = 0;                      ///< Γ
};

/// Computes the step by scaling and squaring with a degree-18 Taylor polynomial, the same
/// arithmetic as the hand-fused reference (bench/reference/fused_reference.cc), so that the blocks
/// reproduce its series to rounding. Allocation-free (fixed-size Eigen); dt > 0 and finite
/// coefficients are the caller's to check.
SecondOrderStep DiscretiseSecondOrder(double a21, double a22, double b2, double dt);

/// A discretisation cached in a block's discrete state, keyed by the numeric parameters it was
/// computed from, so that a parameter set in the Context (sweeps) is picked up at the next tick
/// without recomputing the matrix exponential at every tick. Layout: kSize doubles,
/// [key0, key1, key2, p11, p12, p21, p22, g1, g2].
struct CachedSecondOrderStep {
  static constexpr int kSize = 9;
  /// Writes `step` and the key it was computed for into `slot` (kSize doubles).
  static void Store(double key0, double key1, double key2, const SecondOrderStep& step,
                    double* slot);
  /// True if `slot` was computed for this key.
  static bool Matches(const double* slot, double key0, double key1, double key2) {
    return slot[0] == key0 && slot[1] == key1 && slot[2] == key2;
  }
  static SecondOrderStep Load(const double* slot) {
    return {slot[3], slot[4], slot[5], slot[6], slot[7], slot[8]};
  }
};

}  // namespace forcesync::control
