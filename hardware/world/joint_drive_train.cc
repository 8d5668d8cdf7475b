#include "hardware/world/joint_drive_train.h"

#include <cmath>
#include <cstdio>

namespace forcesync::hardware::world {

std::vector<std::string> Problems(const JointDriveTrain& t, const std::string& prefix) {
  std::vector<std::string> out;
  auto bad = [&](const char* name, double v, const char* allowed) {
    char buffer[48];
    std::snprintf(buffer, sizeof buffer, "%g", v);
    out.push_back(prefix + name + " = " + buffer + " is not allowed: " + allowed);
  };
  if (!(std::isfinite(t.gear_ratio) && t.gear_ratio > 0))
    bad("gear_ratio", t.gear_ratio, "motor turns per joint turn, finite and > 0");
  if (!(t.efficiency > 0 && t.efficiency <= 1)) bad("efficiency", t.efficiency, "in (0, 1]");
  if (!(std::isfinite(t.torque_constant_nm_per_a) && t.torque_constant_nm_per_a > 0))
    bad("torque_constant", t.torque_constant_nm_per_a, "[N m/A], finite and > 0");
  if (!(t.sign == 1.0 || t.sign == -1.0)) bad("sign", t.sign, "+1 or -1");
  return out;
}

}  // namespace forcesync::hardware::world
