#include "hardware/world/sensor_to_hand_mapping.h"

#include <cmath>
#include <cstdio>

namespace forcesync::hardware::world {

std::vector<std::string> Problems(const SensorToHandMapping& m, const std::string& prefix) {
  std::vector<std::string> out;
  char buffer[64];
  if (m.in_plane[0] == m.in_plane[1])
    out.push_back(prefix + "in_plane = " + std::string(SensorAxisName(m.in_plane[0])) +
                  std::string(SensorAxisName(m.in_plane[1])) +
                  " is not allowed: two different axes of the sensor's frame (xy, yz, zx, …)");
  if (!std::isfinite(m.mounting_angle_rad)) {
    std::snprintf(buffer, sizeof buffer, "%g", m.mounting_angle_rad);
    out.push_back(prefix + "mounting_angle = " + buffer + " is not allowed: finite [rad]");
  }
  if (!(m.sign == 1.0 || m.sign == -1.0)) {
    std::snprintf(buffer, sizeof buffer, "%g", m.sign);
    out.push_back(prefix + "sign = " + buffer + " is not allowed: +1 or -1");
  }
  return out;
}

std::array<double, 2> HandForceInBaseFrame(const SensorToHandMapping& m, double q1, double q2,
                                           const netft::NetFtWrench& w) {
  const double fa = w.force_N[static_cast<int>(m.in_plane[0])];
  const double fb = w.force_N[static_cast<int>(m.in_plane[1])];
  const double phi = q1 + q2 + m.mounting_angle_rad;
  const double c = std::cos(phi), s = std::sin(phi);
  return {c * fa - s * fb, s * fa + c * fb};
}

double InteractionForceAlongX(const SensorToHandMapping& m, double q1, double q2,
                              const netft::NetFtWrench& w) {
  return m.sign * HandForceInBaseFrame(m, q1, q2, w)[0];
}

}  // namespace forcesync::hardware::world
