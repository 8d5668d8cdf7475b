#pragma once

#include <string>

#include "systems/framework/leaf_system.h"

namespace forcesync::plants {

/// A point-to-point motion intention with the minimum-jerk profile (Flash & Hogan):
///
///     x_h(t) = x0 + (x1 − x0) (10 τ³ − 15 τ⁴ + 6 τ⁵),   τ = clamp((t − t0)/(t1 − t0), 0, 1),
///
/// so x_h = x0 before t0, x1 after t1, with zero velocity and acceleration at both ends.
///
///   ┌───────────────────┐──▶ x_h        double [m]
///   │ MinimumJerkSource │──▶ x_h_dot    double [m/s]
///   └───────────────────┘
/// No inputs (Feedthrough::None()), no state: a function of time.
/// Parameters: numeric "x0", "x1" [m] (any finite value); structural t0 [s] (finite) < t1 [s]
/// (finite), refused otherwise with systems::ParameterError.
class MinimumJerkSource final : public systems::LeafSystem {
 public:
  MinimumJerkSource(std::string name, double x0, double x1, double t0, double t1);

  const systems::OutputPort<double>& get_output() const { return y_; }
  const systems::OutputPort<double>& get_velocity_output() const { return ydot_; }

  /// The profile's shape s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its derivative ds/dτ (τ clamped to [0, 1]).
  static double Shape(double tau);
  static double ShapeDerivative(double tau);

 private:
  double t0_, t1_;
  int x0_, x1_;
  systems::OutputPort<double> y_, ydot_;
};

}  // namespace forcesync::plants
