#include "systems/control/impedance_filter.h"

#include <limits>

#include "systems/control/second_order_discretisation.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

namespace {

constexpr double kTiny = std::numeric_limits<double>::min();
constexpr double kMax = 1e12;

std::string ParameterName(const char* base, int axis, int n) {
  return n == 1 ? std::string(base) : std::string(base) + "[" + std::to_string(axis) + "]";
}

}  // namespace

template <int N>
ImpedanceFilter<N>::ImpedanceFilter(std::string name, const Signal& m_d, const Signal& c_d,
                                    const Signal& g_d, double period)
    : LeafSystem(std::move(name)), period_(period) {
  const std::string who = "ImpedanceFilter '" + this->name() + "': ";
  systems::CheckPositive(who + "period [s]", period);
  Eigen::VectorXd initial = Eigen::VectorXd::Zero(kStatePerAxis * N);
  for (int i = 0; i < N; ++i) {
    const double m = AxisComponent<N>(m_d, i), c = AxisComponent<N>(c_d, i),
                 g = AxisComponent<N>(g_d, i);
    const std::string mn = ParameterName("m_d", i, N), cn = ParameterName("c_d", i, N),
                      gn = ParameterName("g_d", i, N);
    systems::CheckPositive(who + "inertia " + mn + " [kg]", m);
    systems::CheckPositive(who + "damping " + cn + " [N s/m]", c);
    systems::CheckNonNegative(who + "stiffness " + gn + " [N/m]", g);
    m_[i] = DeclareNumericParameter(mn, m, kTiny, kMax);
    c_[i] = DeclareNumericParameter(cn, c, kTiny, kMax);
    g_[i] = DeclareNumericParameter(gn, g, 0.0, kMax);
    CachedSecondOrderStep::Store(m, c, g, DiscretiseSecondOrder(-g / m, -c / m, 1.0 / m, period),
                                 initial.data() + kStatePerAxis * i + 4);
  }
  f_ = DeclareInputPort<Signal>("f");
  DeclareDiscreteState(initial);
  DeclarePeriodicDiscreteUpdate(period, 0.0, [this](const Context& ctx, std::span<double> s) {
    const Signal& f = EvalInput(ctx, f_);
    for (int i = 0; i < N; ++i) {
      double* a = s.data() + kStatePerAxis * i;
      const double m = parameter(ctx, m_[i]), c = parameter(ctx, c_[i]), g = parameter(ctx, g_[i]);
      if (!CachedSecondOrderStep::Matches(a + 4, m, c, g))
        CachedSecondOrderStep::Store(
            m, c, g, DiscretiseSecondOrder(-g / m, -c / m, 1.0 / m, period_), a + 4);
      const SecondOrderStep p = CachedSecondOrderStep::Load(a + 4);
      const double w = a[0], v = a[1], fi = AxisComponent<N>(f, i);
      a[2] = w;  // outputs of tick k: the state at t_k
      a[3] = v;
      a[0] = p.p11 * w + p.p12 * v + p.g1 * fi;
      a[1] = p.p21 * w + p.p22 * v + p.g2 * fi;
    }
  });
  auto held = [this](int offset) {
    return [this, offset](const Context& ctx, Signal* y) {
      const auto s = discrete_state(ctx);
      for (int i = 0; i < N; ++i) AxisComponent<N>(*y, i) = s[kStatePerAxis * i + offset];
    };
  };
  y_ = DeclareOutputPort<Signal>("f_filtered", held(2), Feedthrough::None().TimeInvariant());
  ydot_ = DeclareOutputPort<Signal>("f_filtered_dot", held(3), Feedthrough::None().TimeInvariant());
}

template class ImpedanceFilter<1>;
template class ImpedanceFilter<2>;

}  // namespace forcesync::control
