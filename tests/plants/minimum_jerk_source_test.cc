#include "plants/minimum_jerk_source.h"

#include <gtest/gtest.h>

#include <cmath>

#include "systems/simulation/simulator.h"

namespace forcesync::plants {
namespace {

TEST(MinimumJerkSourceTest, ProfileEndpointsMidpointAndVelocity) {
  MinimumJerkSource src("xh", 0.2, 0.3, 1.0, 3.0);
  systems::Simulator sim(src, src.CreateDefaultContext());
  systems::Logger log(0.01);
  log.AddPort(src.get_output(), "x");
  log.AddPort(src.get_velocity_output(), "v");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(4.0).ok());
  for (int r = 0; r < log.num_rows(); ++r) {
    const double t = log.at(r, 0), x = log.at(r, 1), v = log.at(r, 2);
    const double tau = std::clamp((t - 1.0) / 2.0, 0.0, 1.0);
    EXPECT_NEAR(x,
                0.2 + 0.1 * (10 * std::pow(tau, 3) - 15 * std::pow(tau, 4) + 6 * std::pow(tau, 5)),
                1e-15);
    if (t <= 1.0 || t >= 3.0) {
      EXPECT_EQ(v, 0.0) << t;
    }
    // Velocity is the derivative of the position (central differences of the profile).
    if (t > 1.01 && t < 2.99) {
      const double h = 1e-6;
      const auto p = [](double s) {
        const double u = std::clamp((s - 1.0) / 2.0, 0.0, 1.0);
        return 0.2 + 0.1 * (10 * u * u * u - 15 * u * u * u * u + 6 * u * u * u * u * u);
      };
      EXPECT_NEAR(v, (p(t + h) - p(t - h)) / (2 * h), 1e-8) << t;
    }
  }
  EXPECT_EQ(log.at(0, 1), 0.2);
  EXPECT_DOUBLE_EQ(log.at(200, 1), 0.25);  // t = 2: the midpoint
  EXPECT_EQ(log.at(log.num_rows() - 1, 1), 0.3);
  EXPECT_NEAR(log.at(200, 2), 0.1 * 30 * 0.0625 / 2.0, 1e-15);  // peak 1.875 Δx/T
}

TEST(MinimumJerkSourceTest, RefusesBadTimes) {
  EXPECT_THROW(MinimumJerkSource("xh", 0.2, 0.3, 2.0, 2.0), systems::ParameterError);
  EXPECT_THROW(MinimumJerkSource("xh", 0.2, NAN, 0.0, 2.0), systems::ParameterError);
}

}  // namespace
}  // namespace forcesync::plants
