#pragma once

// ODE problems and helpers shared by the integrator tests.

#include <cmath>
#include <limits>
#include <string>

#include "systems/simulation/integrator.h"

namespace forcesync::systems::test {

class Decay final : public OdeRhs {
 public:
  explicit Decay(double rate) : rate_(rate) {}
  void operator()(double /*t*/, const double* x, double* xdot) override { xdot[0] = -rate_ * x[0]; }

 private:
  double rate_;
};

class Oscillator final : public OdeRhs {
 public:
  explicit Oscillator(double omega) : omega_(omega) {}
  void operator()(double /*t*/, const double* x, double* xdot) override {
    xdot[0] = x[1];
    xdot[1] = -omega_ * omega_ * x[0];
  }
  double q(double t) const { return std::cos(omega_ * t); }
  double v(double t) const { return -omega_ * std::sin(omega_ * t); }

 private:
  double omega_;
};

class NanAfter final : public OdeRhs {
 public:
  explicit NanAfter(double t_bad) : t_bad_(t_bad) {}
  void operator()(double t, const double* /*x*/, double* xdot) override {
    xdot[0] = t < t_bad_ ? 1.0 : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  double t_bad_;
};

inline void IntegrateTo(Integrator& integrator, double t_end) {
  while (integrator.time() < t_end) integrator.Step(t_end);
}

inline double TimeInMessage(const std::string& message) {
  const std::string key = "at t = ";
  const std::size_t at = message.find(key);
  if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
  return std::strtod(message.c_str() + at + key.size(), nullptr);
}

}  // namespace forcesync::systems::test
