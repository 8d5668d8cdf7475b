#pragma once

#include <string>

#include "control/intention_estimate.h"
#include "systems/framework/framework_error.h"

namespace forcesync::control::internal {

/// Refuses a non-finite initial estimate, naming the block and the component.
inline void CheckInitialEstimate(const std::string& who, const IntentionEstimate& e) {
  systems::CheckParameterRange(who + "initial x_h_hat [m]", e.x_h_hat, -1e300, 1e300);
  systems::CheckParameterRange(who + "initial c_h_hat [s]", e.c_h_hat, -1e300, 1e300);
  systems::CheckParameterRange(who + "initial k1_hat [-]", e.k1_hat, -1e300, 1e300);
  systems::CheckParameterRange(who + "initial k2_hat [s]", e.k2_hat, -1e300, 1e300);
}

/// Largest value of a numeric gain declared as a parameter.
constexpr double kMaxGain = 1e12;

}  // namespace forcesync::control::internal
