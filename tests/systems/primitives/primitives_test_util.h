#pragma once

// Helpers shared by the primitives tests.

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "systems/framework/framework_error.h"
#include "systems/simulation/integrator.h"
#include "systems/simulation/simulator.h"

namespace forcesync::primitives::test {

/// The message of the systems::ParameterError that `f` throws, or "(no ParameterError)".
template <class F>
std::string ParameterErrorOf(F f) {
  try {
    f();
  } catch (const systems::ParameterError& e) {
    return e.what();
  }
  return "(no ParameterError)";
}

/// Tight tolerances for closed-form comparisons; rk4 at 1e-4 s.
inline systems::SimulatorConfig TightConfig(systems::IntegratorKind kind) {
  systems::SimulatorConfig config;
  config.integrator = kind;
  config.settings.rtol = 1e-10;
  config.settings.atol = 1e-12;
  config.settings.fixed_step = 1e-4;
  return config;
}

inline const std::vector<systems::IntegratorKind>& AllIntegratorKinds() {
  static const std::vector<systems::IntegratorKind> kinds = {
      systems::IntegratorKind::kCvodeAdams, systems::IntegratorKind::kCvodeBdf,
      systems::IntegratorKind::kDopri5, systems::IntegratorKind::kRk4};
  return kinds;
}

/// For INSTANTIATE_TEST_SUITE_P: "cvode_adams", "dopri5", …
inline std::string KindName(const ::testing::TestParamInfo<systems::IntegratorKind>& info) {
  std::string name(systems::IntegratorKindName(info.param));
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

/// The latest event time offset + k·period ≤ t (computed as the Simulator does), or −1 if none.
inline double LastSampleTime(double t, double period, double offset) {
  if (t < offset) return -1.0;
  long k = 0;
  while (offset + static_cast<double>(k + 1) * period <= t) ++k;
  return offset + static_cast<double>(k) * period;
}

}  // namespace forcesync::primitives::test
