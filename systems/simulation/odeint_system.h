#pragma once

// Internal to the Boost.Odeint integrators (dopri5_integrator.cc, rk4_integrator.cc).

#include <sstream>
#include <string>
#include <vector>

#include "systems/simulation/integrator.h"

namespace forcesync::systems::internal {

/// An OdeRhs in odeint's system signature (x, dxdt, t), counting the evaluations.
struct OdeintCountingSystem {
  OdeRhs* rhs;
  long* evaluations;
  void operator()(const std::vector<double>& x, std::vector<double>& dxdt, double t) const {
    ++*evaluations;
    (*rhs)(t, x.data(), dxdt.data());
  }
};

/// A time or step size with all 17 digits, for error messages.
inline std::string DescribeDouble(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

}  // namespace forcesync::systems::internal
