#include "analysis/force_metrics.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace forcesync::analysis {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

[[noreturn]] void Refuse(const char* what, const std::string& why) {
  throw std::invalid_argument(std::string(what) + ": " + why);
}

// Checks sizes, emptiness, monotonicity of t and finiteness of both.
void CheckSeries(const char* what, const std::vector<double>& t, const std::vector<double>& v,
                 const char* v_name) {
  if (t.empty() && v.empty()) Refuse(what, "empty series (no samples)");
  if (t.size() != v.size())
    Refuse(what, "t has " + std::to_string(t.size()) + " samples but " + v_name + " has " +
                     std::to_string(v.size()));
  for (size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]))
      Refuse(what, "t[" + std::to_string(i) + "] = " + Num(t[i]) + " is not finite");
    if (!std::isfinite(v[i]))
      Refuse(what, std::string(v_name) + "[" + std::to_string(i) + "] = " + Num(v[i]) +
                       " is not finite (at t = " + Num(t[i]) + " s)");
    if (i > 0 && !(t[i] > t[i - 1]))
      Refuse(what, "t is not strictly increasing: t[" + std::to_string(i) + "] = " + Num(t[i]) +
                       " after t[" + std::to_string(i - 1) + "] = " + Num(t[i - 1]));
  }
}

// Cumulative trapezoid integral of g over t: c[i] = ∫_{t0}^{t_i} g.
std::vector<double> Cumulative(const std::vector<double>& t, const std::vector<double>& g) {
  std::vector<double> c(t.size(), 0.0);
  for (size_t i = 1; i < t.size(); ++i)
    c[i] = c[i - 1] + 0.5 * (t[i] - t[i - 1]) * (g[i] + g[i - 1]);
  return c;
}

// ∫_{t0}^{x} of the piecewise-linear interpolant of g, for t0 ≤ x ≤ t1.
double CumulativeAt(const std::vector<double>& t, const std::vector<double>& g,
                    const std::vector<double>& c, double x) {
  if (x <= t.front()) return 0.0;
  if (x >= t.back()) return c.back();
  const size_t j = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin()) - 1;
  const double s = (x - t[j]) / (t[j + 1] - t[j]);
  const double gx = g[j] + s * (g[j + 1] - g[j]);
  return c[j] + 0.5 * (x - t[j]) * (g[j] + gx);
}

}  // namespace

ForceMetrics ComputeForceMetrics(const std::vector<double>& t, const std::vector<double>& f,
                                 const MetricsOptions& options) {
  constexpr const char* kWhat = "ComputeForceMetrics";
  CheckSeries(kWhat, t, f, "f");
  if (!(options.threshold > 0.0) || !std::isfinite(options.threshold))
    Refuse(kWhat, "threshold = " + Num(options.threshold) + " N must be finite and > 0");
  if (options.period && (!(*options.period > 0.0) || !std::isfinite(*options.period)))
    Refuse(kWhat, "period = " + Num(*options.period) + " s must be finite and > 0");

  ForceMetrics m;
  const size_t n = t.size();
  m.threshold = options.threshold;
  m.initial_value = f.front();
  m.final_value = f.back();
  m.final_abs = std::abs(f.back());
  m.duration = t.back() - t.front();
  std::vector<double> f2(n);
  for (size_t i = 0; i < n; ++i) {
    f2[i] = f[i] * f[i];
    m.peak_abs = std::max(m.peak_abs, std::abs(f[i]));
  }
  const std::vector<double> c = Cumulative(t, f2);
  m.l2_norm = std::sqrt(c.back());
  m.rms = n == 1 ? std::abs(f.front()) : std::sqrt(c.back() / m.duration);

  // Last sample at or above the threshold.
  size_t last_above = n;
  for (size_t i = n; i-- > 0;) {
    if (!(std::abs(f[i]) < options.threshold)) {
      last_above = i;
      break;
    }
  }
  if (last_above == n) {
    m.time_below = t.front();
    m.settles = true;
  } else if (last_above + 1 < n) {
    const size_t i = last_above;
    const double a0 = std::abs(f[i]), a1 = std::abs(f[i + 1]);
    double tb = t[i + 1];
    if (options.interpolate_time_below && a0 > a1)
      tb = t[i] + (a0 - options.threshold) / (a0 - a1) * (t[i + 1] - t[i]);
    m.time_below = std::clamp(tb, t[i], t[i + 1]);
    m.settles = true;
  }

  if (options.period) {
    const double period = *options.period;
    const double s0 = options.period_start.value_or(t.front());
    if (!std::isfinite(s0) || s0 < t.front() || s0 > t.back())
      Refuse(kWhat, "period_start = " + Num(s0) + " s is outside the samples [" + Num(t.front()) +
                        ", " + Num(t.back()) + "] s");
    const double eps = 1e-9 * period;
    for (long k = 0;; ++k) {
      const double a = s0 + static_cast<double>(k) * period;
      const double b = a + period;
      if (b > t.back() + eps) break;
      const double b_used = std::min(b, t.back());
      const double integral = CumulativeAt(t, f2, c, b_used) - CumulativeAt(t, f2, c, a);
      m.rms_per_period.push_back(std::sqrt(std::max(integral, 0.0) / (b_used - a)));
    }
  }
  return m;
}

double MaxAbs(const std::vector<double>& v) {
  if (v.empty()) Refuse("MaxAbs", "empty series (no samples)");
  double m = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (std::isnan(v[i])) Refuse("MaxAbs", "v[" + std::to_string(i) + "] is NaN");
    m = std::max(m, std::abs(v[i]));
  }
  return m;
}

double MaxAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) Refuse("MaxAbsDifference", "empty series (no samples)");
  if (a.size() != b.size())
    Refuse("MaxAbsDifference",
           "a has " + std::to_string(a.size()) + " samples but b has " + std::to_string(b.size()));
  double m = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = a[i] - b[i];
    if (std::isnan(d)) Refuse("MaxAbsDifference", "a[i] − b[i] is NaN at i = " + std::to_string(i));
    m = std::max(m, std::abs(d));
  }
  return m;
}

double MaxAbsAfter(const std::vector<double>& t, const std::vector<double>& v, double t_start) {
  CheckSeries("MaxAbsAfter", t, v, "v");
  const auto first = std::lower_bound(t.begin(), t.end(), t_start);
  if (first == t.end())
    Refuse("MaxAbsAfter", "no sample at or after t_start = " + Num(t_start) +
                              " s (last t = " + Num(t.back()) + " s)");
  double m = 0.0;
  for (size_t i = static_cast<size_t>(first - t.begin()); i < v.size(); ++i)
    m = std::max(m, std::abs(v[i]));
  return m;
}

double TrapezoidIntegral(const std::vector<double>& t, const std::vector<double>& v) {
  CheckSeries("TrapezoidIntegral", t, v, "v");
  double s = 0.0;
  for (size_t i = 1; i < t.size(); ++i) s += 0.5 * (t[i] - t[i - 1]) * (v[i] + v[i - 1]);
  return s;
}

double Rms(const std::vector<double>& t, const std::vector<double>& v) {
  CheckSeries("Rms", t, v, "v");
  if (t.size() == 1) return std::abs(v.front());
  double s = 0.0;
  for (size_t i = 1; i < t.size(); ++i)
    s += 0.5 * (t[i] - t[i - 1]) * (v[i] * v[i] + v[i - 1] * v[i - 1]);
  return std::sqrt(s / (t.back() - t.front()));
}

}  // namespace forcesync::analysis
