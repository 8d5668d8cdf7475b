#include "control/impedance_filter.h"

#include <limits>

#include "control/second_order_discretisation.h"

namespace forcesync::control {

using systems::Context;
using systems::Feedthrough;

namespace {

constexpr double kTiny = std::numeric_limits<double>::min();
constexpr double kMax = 1e12;

std::string AxisName(const char* base, int axis, int n) {
  return n == 1 ? std::string(base) : std::string(base) + "[" + std::to_string(axis) + "]";
}

}  // namespace

template <int N>
ImpedanceFilter<N>::ImpedanceFilter(std::string name, const Signal& m_d, const Signal& c_d,
                                    const Signal& g_d, double period)
    : LeafSystem(std::move(name)), period_(period) {
  const std::string who = "ImpedanceFilter '" + this->name() + "': ";
  systems::CheckPositive(who + "period [s]", period);
  Eigen::VectorXd cache = Eigen::VectorXd::Zero(kCachePerAxis * N);
  std::vector<std::string> names;
  for (int i = 0; i < N; ++i) {
    const double m = AxisComponent<N>(m_d, i), c = AxisComponent<N>(c_d, i),
                 g = AxisComponent<N>(g_d, i);
    const std::string mn = AxisName("m_d", i, N), cn = AxisName("c_d", i, N),
                      gn = AxisName("g_d", i, N);
    systems::CheckPositive(who + "inertia " + mn + " [kg]", m);
    systems::CheckPositive(who + "damping " + cn + " [N s/m]", c);
    systems::CheckNonNegative(who + "stiffness " + gn + " [N/m]", g);
    m_[i] = DeclareNumericParameter(mn, m, kTiny, kMax, "kg");
    c_[i] = DeclareNumericParameter(cn, c, kTiny, kMax, "N s/m");
    g_[i] = DeclareNumericParameter(gn, g, 0.0, kMax, "N/m");
    CachedSecondOrderStep::Store(m, c, g, DiscretiseSecondOrder(-g / m, -c / m, 1.0 / m, period),
                                 cache.data() + kCachePerAxis * i + 2);
    names.push_back(AxisName("f_filtered", i, N));
    names.push_back(AxisName("f_filtered_dot", i, N));
  }
  f_ = DeclareInputPort<Signal>("f");
  DeclareDiscreteState(Eigen::VectorXd::Zero(2 * N), std::move(names));
  DeclareCache(cache);
  DeclarePeriodicDiscreteUpdate(period, 0.0, &ImpedanceFilter::Update);
  y_ = DeclareOutputPort<Signal>("f_filtered", &ImpedanceFilter::CalcFiltered,
                                 Feedthrough::None().TimeInvariant());
  ydot_ = DeclareOutputPort<Signal>("f_filtered_dot", &ImpedanceFilter::CalcFilteredDot,
                                    Feedthrough::None().TimeInvariant());
}

template <int N>
void ImpedanceFilter<N>::Update(const Context& ctx, std::span<double> s) const {
  const Signal& f = EvalInput(ctx, f_);
  std::span<double> cache = mutable_cache(ctx);
  for (int i = 0; i < N; ++i) {
    double* a = cache.data() + kCachePerAxis * i;
    double* step = a + 2;
    const double m = parameter(ctx, m_[i]), c = parameter(ctx, c_[i]), g = parameter(ctx, g_[i]);
    if (!CachedSecondOrderStep::Matches(step, m, c, g))
      CachedSecondOrderStep::Store(m, c, g, DiscretiseSecondOrder(-g / m, -c / m, 1.0 / m, period_),
                                   step);
    const SecondOrderStep p = CachedSecondOrderStep::Load(step);
    const double w = s[2 * i], v = s[2 * i + 1], fi = AxisComponent<N>(f, i);
    a[0] = w;  // outputs of tick k: the state at t_k
    a[1] = v;
    s[2 * i] = p.p11 * w + p.p12 * v + p.g1 * fi;
    s[2 * i + 1] = p.p21 * w + p.p22 * v + p.g2 * fi;
  }
}

template <int N>
void ImpedanceFilter<N>::OnParameterChanged(Context& ctx, int index, double) const {
  std::span<double> cache = mutable_cache(ctx);
  for (int i = 0; i < N; ++i) {
    if (index != m_[i] && index != c_[i] && index != g_[i]) continue;
    const double m = parameter(ctx, m_[i]), c = parameter(ctx, c_[i]), g = parameter(ctx, g_[i]);
    CachedSecondOrderStep::Store(m, c, g, DiscretiseSecondOrder(-g / m, -c / m, 1.0 / m, period_),
                                 cache.data() + kCachePerAxis * i + 2);
  }
}

template <int N>
void ImpedanceFilter<N>::CalcFiltered(const Context& ctx, Signal* y) const {
  const auto held = cache(ctx);
  for (int i = 0; i < N; ++i) AxisComponent<N>(*y, i) = held[kCachePerAxis * i];
}

template <int N>
void ImpedanceFilter<N>::CalcFilteredDot(const Context& ctx, Signal* y) const {
  const auto held = cache(ctx);
  for (int i = 0; i < N; ++i) AxisComponent<N>(*y, i) = held[kCachePerAxis * i + 1];
}

template class ImpedanceFilter<1>;
template class ImpedanceFilter<2>;

}  // namespace forcesync::control
