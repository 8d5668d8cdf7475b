#pragma once

#include <string>

#include "control/axis_vector.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::control {

/// The impedance model's force filter (12), per axis i = 0..N−1 (diagonal M_d, C_d, G_d):
///
///     m_d f̈' + c_d ḟ' + g_d f' = f,
///
/// so that the impedance model (10) becomes x = x0 − f' (11). Discrete at the controller period
/// dt (default 1 ms, offset 0), exact zero-order-hold discretisation (docs/controller_recipe.md
/// §4 stage 1), state (w, v) = (f', ḟ'), (w, v)_0 = (0, 0):
///
///     output for tick k:  f'_k = w_k,  ḟ'_k = v_k   (the state at t_k: never the tick-k input);
///     update:  [w; v]_{k+1} = Φ [w; v]_k + Γ f_k,
///              [Φ Γ; 0 1] = expm([[0, 1, 0], [−g_d/m_d, −c_d/m_d, 1/m_d], [0, 0, 0]] dt).
///
///            ┌─────────────────┐
///   f ──────▶│ ImpedanceFilter │──▶ f_filtered       f'  [m]
///            │      (12)       │──▶ f_filtered_dot   ḟ'  [m/s]
///            └─────────────────┘
///
/// Ports: AxisVector<N> (double for N = 1, Eigen::Matrix<double, N, 1> otherwise). Input f [N],
/// the sampled interaction force with the paper's sign (MeasurementSampler's "f"). Outputs show
/// the discrete state (Feedthrough::None().TimeInvariant()), held over [t_k, t_{k+1}).
///
/// Parameters (numeric, per axis; "m_d", "c_d", "g_d" for N = 1, "m_d[i]", … otherwise):
/// m_d [kg] in (0, 1e12], c_d [N s/m] in (0, 1e12], g_d [N/m] in [0, 1e12]. The recipe's values
/// are m_d = 1.5, c_d = 150, g_d = 0 (the damping-control baseline and the estimator laws alike).
/// Structural: period dt > 0 [s].
///
/// Discrete state, 2 per axis: (w, v) = (f', ḟ') for the next tick ("f_filtered", "f_filtered_dot",
/// with "[i]" for N > 1).
/// Cache, 11 per axis: the held outputs f'_k, ḟ'_k, and Φ, Γ with the (m_d, c_d, g_d) they were
/// computed for (CachedSecondOrderStep): a parameter changed in the Context is picked up at the
/// next tick.
///
/// Live changes (ParameterTuner): at once, bumpless by construction (the outputs are the state);
/// OnParameterChanged recomputes Φ, Γ.
template <int N>
class ImpedanceFilter final : public systems::LeafSystem {
 public:
  using Signal = AxisVector<N>;
  static constexpr int kCachePerAxis = 11;

  /// Refuses (systems::ParameterError naming block, parameter, value and range) m_d ≤ 0, c_d ≤ 0,
  /// g_d < 0, non-finite values and period ≤ 0.
  ImpedanceFilter(std::string name, const Signal& m_d, const Signal& c_d, const Signal& g_d,
                  double period = 1e-3);

  const systems::InputPort<Signal>& get_input() const { return f_; }
  const systems::OutputPort<Signal>& get_output() const { return y_; }
  const systems::OutputPort<Signal>& get_derivative_output() const { return ydot_; }
  double period() const { return period_; }

  /// A change of m_d, c_d or g_d during a run (ParameterTuner) recomputes that axis' Φ, Γ at
  /// once; the state (f', ḟ') is kept, so the outputs — the state — are continuous and the new
  /// dynamics act from the tick of the change on.
  void OnParameterChanged(systems::Context& context, int index, double old_value) const override;

 private:
  void Update(const systems::Context& context, std::span<double> state) const;
  void CalcFiltered(const systems::Context& context, Signal* y) const;
  void CalcFilteredDot(const systems::Context& context, Signal* y) const;

  double period_;
  int m_[N], c_[N], g_[N];
  systems::InputPort<Signal> f_;
  systems::OutputPort<Signal> y_, ydot_;
};

extern template class ImpedanceFilter<1>;
extern template class ImpedanceFilter<2>;

}  // namespace forcesync::control
