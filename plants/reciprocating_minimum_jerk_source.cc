#include "plants/reciprocating_minimum_jerk_source.h"

#include <cmath>

#include "plants/minimum_jerk_source.h"

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

ReciprocatingMinimumJerkSource::ReciprocatingMinimumJerkSource(std::string name, double x0,
                                                               double x1, double period,
                                                               double stroke_duration)
    : LeafSystem(std::move(name)), period_(period), stroke_(stroke_duration) {
  const std::string who = "ReciprocatingMinimumJerkSource '" + this->name() + "': ";
  systems::CheckParameterRange(who + "x0", x0, -1e300, 1e300);
  systems::CheckParameterRange(who + "x1", x1, -1e300, 1e300);
  systems::CheckPositive(who + "period [s]", period);
  systems::CheckPositive(who + "stroke duration [s]", stroke_duration);
  systems::CheckParameterRange(who + "stroke duration [s] (at most half the period)",
                               stroke_duration, 0.0, period / 2.0);
  x0_ = DeclareNumericParameter("x0", x0, -1e300, 1e300, "m or rad");
  x1_ = DeclareNumericParameter("x1", x1, -1e300, 1e300, "m or rad");
  y_ = DeclareOutputPort<double>("x_h", &ReciprocatingMinimumJerkSource::CalcPosition,
                                 Feedthrough::None());
  ydot_ = DeclareOutputPort<double>("x_h_dot", &ReciprocatingMinimumJerkSource::CalcVelocity,
                                    Feedthrough::None());
}

double ReciprocatingMinimumJerkSource::PeriodTime(double t) const {
  const double tau = std::fmod(t, period_);
  return tau < 0.0 ? tau + period_ : tau;
}

double ReciprocatingMinimumJerkSource::Phase(double t) const {
  const double tau = PeriodTime(t);
  const double a1 = period_ / 4.0 - stroke_ / 2.0, a2 = 3.0 * period_ / 4.0 - stroke_ / 2.0;
  return MinimumJerkSource::Shape((tau - a1) / stroke_) -
         MinimumJerkSource::Shape((tau - a2) / stroke_);
}

double ReciprocatingMinimumJerkSource::PhaseRate(double t) const {
  const double tau = PeriodTime(t);
  const double a1 = period_ / 4.0 - stroke_ / 2.0, a2 = 3.0 * period_ / 4.0 - stroke_ / 2.0;
  return (MinimumJerkSource::ShapeDerivative((tau - a1) / stroke_) -
          MinimumJerkSource::ShapeDerivative((tau - a2) / stroke_)) /
         stroke_;
}

void ReciprocatingMinimumJerkSource::CalcPosition(const Context& c, double* y) const {
  const double a = parameter(c, x0_), b = parameter(c, x1_);
  *y = a + (b - a) * Phase(c.time());
}

void ReciprocatingMinimumJerkSource::CalcVelocity(const Context& c, double* y) const {
  const double a = parameter(c, x0_), b = parameter(c, x1_);
  *y = (b - a) * PhaseRate(c.time());
}

}  // namespace forcesync::plants
