#include "systems/simulation/integrator.h"

#include <cmath>
#include <sstream>
#include <string>

#include "systems/simulation/cvode_integrator.h"
#include "systems/simulation/dopri5_integrator.h"
#include "systems/simulation/rk4_integrator.h"

namespace forcesync::systems {
namespace {

constexpr std::string_view kAllowedKinds = "cvode-adams, cvode-bdf, dopri5, rk4";

template <typename Value>
[[noreturn]] void RefuseSetting(std::string_view name, Value value, std::string_view allowed) {
  std::ostringstream message;
  message << "IntegratorSettings: " << name << " = " << value << " is out of range; allowed "
          << allowed;
  throw std::invalid_argument(message.str());
}

}  // namespace

IntegratorKind ParseIntegratorKind(std::string_view name) {
  if (name == "cvode-adams") return IntegratorKind::kCvodeAdams;
  if (name == "cvode-bdf") return IntegratorKind::kCvodeBdf;
  if (name == "dopri5") return IntegratorKind::kDopri5;
  if (name == "rk4") return IntegratorKind::kRk4;
  std::string message = "unknown integrator '";
  message.append(name);
  message.append("'; allowed: ");
  message.append(kAllowedKinds);
  throw std::invalid_argument(message);
}

std::string_view IntegratorKindName(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::kCvodeAdams:
      return "cvode-adams";
    case IntegratorKind::kCvodeBdf:
      return "cvode-bdf";
    case IntegratorKind::kDopri5:
      return "dopri5";
    case IntegratorKind::kRk4:
      return "rk4";
  }
  throw std::invalid_argument("IntegratorKindName: not an IntegratorKind value " +
                              std::to_string(static_cast<int>(kind)));
}

void IntegratorSettings::Validate() const {
  // Every comparison is written so that NaN fails it.
  if (!(rtol > 0.0 && rtol < 1.0)) RefuseSetting("rtol", rtol, "(0, 1)");
  if (!(atol > 0.0 && std::isfinite(atol))) RefuseSetting("atol", atol, "(0, inf)");
  for (std::size_t i = 0; i < atol_vector.size(); ++i) {
    const double value = atol_vector[i];
    if (!(value > 0.0 && std::isfinite(value))) {
      RefuseSetting("atol_vector[" + std::to_string(i) + "]", value, "(0, inf)");
    }
  }
  if (!(max_step > 0.0)) RefuseSetting("max_step", max_step, "(0, inf]");
  if (!(initial_step >= 0.0 && std::isfinite(initial_step))) {
    RefuseSetting("initial_step", initial_step, "0 (automatic) or (0, inf)");
  }
  if (initial_step > max_step) {
    std::ostringstream allowed;
    allowed << "0 (automatic) or (0, max_step = " << max_step << "]";
    RefuseSetting("initial_step", initial_step, allowed.str());
  }
  if (!(fixed_step > 0.0 && std::isfinite(fixed_step))) {
    RefuseSetting("fixed_step", fixed_step, "(0, inf)");
  }
  if (max_steps <= 0) RefuseSetting("max_steps", max_steps, "[1, inf)");
}

std::unique_ptr<Integrator> MakeIntegrator(IntegratorKind kind,
                                           const IntegratorSettings& settings) {
  switch (kind) {
    case IntegratorKind::kCvodeAdams:
    case IntegratorKind::kCvodeBdf:
      return std::make_unique<CvodeIntegrator>(kind, settings);
    case IntegratorKind::kDopri5:
      return std::make_unique<Dopri5Integrator>(settings);
    case IntegratorKind::kRk4:
      return std::make_unique<Rk4Integrator>(settings);
  }
  throw std::invalid_argument("MakeIntegrator: not an IntegratorKind value " +
                              std::to_string(static_cast<int>(kind)));
}

}  // namespace forcesync::systems
