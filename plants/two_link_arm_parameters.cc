#include "plants/two_link_arm_parameters.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace forcesync::plants {
namespace {

[[noreturn]] void Refuse(const char* name, double value, const std::string& allowed) {
  std::ostringstream message;
  message.precision(17);
  message << "TwoLinkArmParameters: " << name << " = " << value
          << " is out of range; allowed: " << allowed;
  throw std::invalid_argument(message.str());
}

void RequirePositive(const char* name, double value, const char* unit) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    Refuse(name, value, std::string("finite and > 0 ") + unit);
  }
}

void RequireComOffset(const char* name, double value, const char* length_name, double length) {
  if (!std::isfinite(value) || !(value > 0.0) || !(value <= length)) {
    std::ostringstream allowed;
    allowed.precision(17);
    allowed << "0 < " << name << " <= " << length_name << " (= " << length << ") m";
    Refuse(name, value, allowed.str());
  }
}

}  // namespace

void TwoLinkArmParameters::Validate() const {
  RequirePositive("m1", m1, "kg");
  RequirePositive("m2", m2, "kg");
  RequirePositive("l1", l1, "m");
  RequirePositive("l2", l2, "m");
  RequireComOffset("lc1", lc1, "l1", l1);
  RequireComOffset("lc2", lc2, "l2", l2);
  RequirePositive("I1", I1, "kg m^2");
  RequirePositive("I2", I2, "kg m^2");
}

Eigen::Vector3d TwoLinkArmParameters::InnerLoopParameters() const {
  return {m1 * lc1 * lc1 + I1 + m2 * l1 * l1 + m2 * lc2 * lc2 + I2, m2 * l1 * lc2,
          m2 * lc2 * lc2 + I2};
}

}  // namespace forcesync::plants
