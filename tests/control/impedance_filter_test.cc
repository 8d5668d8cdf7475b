#include "control/impedance_filter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/simulation/simulator.h"

namespace forcesync::control {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kDt = 1e-3;

// A constant input is held exactly by the zero-order hold, so the discrete filter's samples are the
// continuous step response of m f'' + c f' = F at the tick times (recipe §4 stage 1).
TEST(ImpedanceFilterTest, PureDampingStepResponseMatchesContinuousSolutionAtTicks) {
  const double m = 1.5, c = 150.0, F = -2.5;
  ImpedanceFilter<1> filter("filter", m, c, 0.0, kDt);
  auto context = filter.CreateDefaultContext();
  context->FixInputPort(filter.get_input(), F);
  systems::Simulator sim(filter, std::move(context));
  systems::Logger log(kDt);
  log.AddPort(filter.get_output(), "w");
  log.AddPort(filter.get_derivative_output(), "v");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(0.2).ok());
  ASSERT_EQ(log.num_rows(), 201);
  const double beta = c / m;
  for (int k = 0; k < log.num_rows(); ++k) {
    const double t = k * kDt;
    const double w = F / c * (t - (1.0 - std::exp(-beta * t)) / beta);
    const double v = F / c * (1.0 - std::exp(-beta * t));
    EXPECT_NEAR(log.at(k, 1), w, 1e-14) << "k = " << k;
    EXPECT_NEAR(log.at(k, 2), v, 1e-13) << "k = " << k;
  }
  // The output at t = 0 is the initial state: it never sees the tick-0 input.
  EXPECT_EQ(log.at(0, 1), 0.0);
  EXPECT_EQ(log.at(0, 2), 0.0);
}

TEST(ImpedanceFilterTest, UnderdampedStepResponseMatchesContinuousSolutionAtTicks) {
  const double m = 1.0, c = 2.0, g = 100.0, F = 3.0;  // ω_n = 10 rad/s, ζ = 0.1
  ImpedanceFilter<1> filter("filter", m, c, g, kDt);
  auto context = filter.CreateDefaultContext();
  context->FixInputPort(filter.get_input(), F);
  systems::Simulator sim(filter, std::move(context));
  systems::Logger log(0.01);
  log.AddPort(filter.get_output(), "w");
  log.AddPort(filter.get_derivative_output(), "v");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(2.0).ok());
  const double wn = 10.0, zeta = 0.1, wd = wn * std::sqrt(1 - zeta * zeta);
  for (int k = 0; k < log.num_rows(); ++k) {
    const double t = log.at(k, 0);
    const double decay = std::exp(-zeta * wn * t);
    const double w =
        F / g *
        (1 - decay * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
    const double v = F / g * wn / std::sqrt(1 - zeta * zeta) * decay * std::sin(wd * t);
    EXPECT_NEAR(log.at(k, 1), w, 1e-12) << "t = " << t;
    EXPECT_NEAR(log.at(k, 2), v, 1e-11) << "t = " << t;
  }
}

// The recipe's closed form for g_d = 0, one tick at a time, with a changing input: the output of
// tick k is the state at t_k, computed from the inputs of ticks 0..k−1 only.
TEST(ImpedanceFilterTest, MatchesRecipeClosedFormWithVaryingInput) {
  const double m = 1.5, c = 150.0;
  ImpedanceFilter<1> filter("filter", m, c, 0.0, kDt);
  systems::Simulator sim(filter, filter.CreateDefaultContext());
  const double beta = c / m, rho = std::exp(-beta * kDt);
  double w = 0.0, v = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double f = std::sin(0.3 * k) - 0.5;
    sim.context().FixInputPort(filter.get_input(), f);
    ASSERT_TRUE(sim.AdvanceTo(k * kDt).ok());
    sim.context().EvalOutputs();
    EXPECT_NEAR(sim.context().GetOutput(filter.get_output()), w, 1e-15) << "k = " << k;
    EXPECT_NEAR(sim.context().GetOutput(filter.get_derivative_output()), v, 1e-14) << "k = " << k;
    const double nw = w + (1 - rho) / beta * v + (kDt - (1 - rho) / beta) / c * f;
    const double nv = rho * v + (1 - rho) / c * f;
    w = nw;
    v = nv;
  }
}

TEST(ImpedanceFilterTest, ParameterSetInContextIsUsed) {
  ImpedanceFilter<1> filter("filter", 1.5, 150.0, 0.0, kDt);
  auto context = filter.CreateDefaultContext();
  context->SetParameter(filter, "c_d", 30.0);
  context->SetParameter(filter, "m_d", 0.3);
  context->FixInputPort(filter.get_input(), 1.0);
  systems::Simulator sim(filter, std::move(context));
  ASSERT_TRUE(sim.AdvanceTo(0.1).ok());
  sim.context().EvalOutputs();
  const double beta = 100.0, t = 0.1;
  EXPECT_NEAR(sim.context().GetOutput(filter.get_output()),
              1.0 / 30.0 * (t - (1.0 - std::exp(-beta * t)) / beta), 1e-14);
}

TEST(ImpedanceFilterTest, PlanarAxesAreIndependent) {
  ImpedanceFilter<2> filter("filter", Eigen::Vector2d(1.5, 1.0), Eigen::Vector2d(150, 2.0),
                            Eigen::Vector2d(0.0, 100.0), kDt);
  auto context = filter.CreateDefaultContext();
  EXPECT_DOUBLE_EQ(context->GetParameter(filter, "g_d[1]"), 100.0);
  context->FixInputPort(filter.get_input(), Eigen::Vector2d(-2.5, 3.0));
  systems::Simulator sim(filter, std::move(context));
  ASSERT_TRUE(sim.AdvanceTo(0.5).ok());
  sim.context().EvalOutputs();
  const Eigen::Vector2d y = sim.context().GetOutput(filter.get_output());
  const double t = 0.5;
  EXPECT_NEAR(y[0], -2.5 / 150 * (t - (1 - std::exp(-100 * t)) / 100), 1e-14);
  const double wn = 10.0, zeta = 0.1, wd = wn * std::sqrt(1 - zeta * zeta);
  EXPECT_NEAR(
      y[1],
      3.0 / 100 *
          (1 - std::exp(-zeta * wn * t) *
                   (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t))),
      1e-12);
}

TEST(ImpedanceFilterTest, RefusesBadParameters) {
  auto message = [](auto make) {
    try {
      make();
    } catch (const systems::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(message([] { ImpedanceFilter<1>("imp", 0.0, 150.0, 0.0); }),
              AllOf(HasSubstr("ImpedanceFilter 'imp'"), HasSubstr("m_d"), HasSubstr("= 0"),
                    HasSubstr("> 0")));
  EXPECT_THAT(message([] { ImpedanceFilter<1>("imp", 1.5, -1.0, 0.0); }),
              AllOf(HasSubstr("c_d"), HasSubstr("= -1"), HasSubstr("> 0")));
  EXPECT_THAT(message([] { ImpedanceFilter<1>("imp", 1.5, 150.0, -2.0); }),
              AllOf(HasSubstr("g_d"), HasSubstr("= -2"), HasSubstr(">= 0")));
  EXPECT_THAT(message([] { ImpedanceFilter<1>("imp", 1.5, 150.0, 0.0, 0.0); }),
              AllOf(HasSubstr("period"), HasSubstr("> 0")));
  EXPECT_THAT(message([] {
                ImpedanceFilter<2>("imp", Eigen::Vector2d(1, NAN), Eigen::Vector2d(1, 1),
                                   Eigen::Vector2d(0, 0));
              }),
              AllOf(HasSubstr("m_d[1]"), HasSubstr("nan")));
  ImpedanceFilter<1> filter("imp", 1.5, 150.0, 0.0);
  auto context = filter.CreateDefaultContext();
  EXPECT_THROW(context->SetParameter(filter, "m_d", -1.0), systems::ParameterError);
}

}  // namespace
}  // namespace forcesync::control
