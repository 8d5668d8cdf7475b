#include "plants/minimum_jerk_source.h"

#include <algorithm>
#include <cmath>

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

double MinimumJerkSource::Shape(double tau) {
  const double s = std::clamp(tau, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

double MinimumJerkSource::ShapeDerivative(double tau) {
  if (!(tau > 0.0 && tau < 1.0)) return 0.0;
  const double u = tau * (1.0 - tau);
  return 30.0 * u * u;
}

MinimumJerkSource::MinimumJerkSource(std::string name, double x0, double x1, double t0, double t1)
    : LeafSystem(std::move(name)), t0_(t0), t1_(t1) {
  const std::string who = "MinimumJerkSource '" + this->name() + "': ";
  systems::CheckParameterRange(who + "x0 [m]", x0, -1e300, 1e300);
  systems::CheckParameterRange(who + "x1 [m]", x1, -1e300, 1e300);
  systems::CheckParameterRange(who + "t0 [s]", t0, -1e300, 1e300);
  systems::CheckParameterRange(who + "t1 [s] (must be > t0 = " + std::to_string(t0) + ")", t1,
                               std::nextafter(t0, 1e300), 1e300);
  x0_ = DeclareNumericParameter("x0", x0, -1e300, 1e300, "m");
  x1_ = DeclareNumericParameter("x1", x1, -1e300, 1e300, "m");
  y_ = DeclareOutputPort<double>(
      "x_h",
      [this](const Context& c, double* y) {
        const double a = parameter(c, x0_), b = parameter(c, x1_);
        *y = a + (b - a) * Shape((c.time() - t0_) / (t1_ - t0_));
      },
      Feedthrough::None());
  ydot_ = DeclareOutputPort<double>(
      "x_h_dot",
      [this](const Context& c, double* y) {
        const double a = parameter(c, x0_), b = parameter(c, x1_);
        *y = (b - a) * ShapeDerivative((c.time() - t0_) / (t1_ - t0_)) / (t1_ - t0_);
      },
      Feedthrough::None());
}

}  // namespace forcesync::plants
