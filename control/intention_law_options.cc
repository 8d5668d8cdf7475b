#include "control/intention_law_options.h"

#include <sstream>
#include <stdexcept>

#include "systems/framework/framework_error.h"

namespace forcesync::control {

std::string_view CHatLawName(CHatLaw law) { return law == CHatLaw::kPaper ? "paper" : "corrected"; }

CHatLaw ParseCHatLaw(std::string_view key, std::string_view text) {
  if (text == "paper") return CHatLaw::kPaper;
  if (text == "corrected") return CHatLaw::kCorrected;
  throw std::invalid_argument(std::string(key) + ": '" + std::string(text) +
                              "' is not a c_h law; allowed: paper, corrected");
}

std::string_view GammaReadingName(GammaReading reading) {
  return reading == GammaReading::kPerTick ? "per-tick" : "continuous";
}

bool IntentionLawOptions::IsPaper() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return c_h_law == CHatLaw::kPaper && boundary_layer == 0.0 && dead_zone == 0.0 && sigma == 0.0 &&
         c_h_hat_max == inf && k1_hat_max == inf && k2_hat_max == inf;
}

void IntentionLawOptions::Validate(const std::string& who) const {
  systems::CheckNonNegative(who + "boundary_layer phi [N]", boundary_layer);
  systems::CheckNonNegative(who + "dead_zone d [N]", dead_zone);
  systems::CheckNonNegative(who + "sigma [1/s]", sigma);
  const std::pair<const char*, double> bounds[] = {
      {"c_h_hat_max [s]", c_h_hat_max}, {"k1_hat_max", k1_hat_max}, {"k2_hat_max [s]", k2_hat_max}};
  for (const auto& [name, value] : bounds)
    if (!(value > 0.0)) {  // +inf allowed (off); NaN and ≤ 0 refused
      std::ostringstream s;
      s << who << name << " = " << value << " is out of range; allowed: > 0 (inf = off)";
      throw systems::ParameterError(s.str());
    }
}

}  // namespace forcesync::control
