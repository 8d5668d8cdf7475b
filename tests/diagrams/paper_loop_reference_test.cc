// The block diagram of the paper's loop against the hand-fused reference (bench/reference), tick by
// tick: every controller in every scenario, on the closed-form arm with RK4 at the reference's
// step, so that both compute the same discrete-time recipe (docs/controller_recipe.md) with the
// same arithmetic. A difference above rounding means a block no longer follows the recipe (a
// one-tick ordering slip shows as ~1e-3 relative, far above these bounds).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "bench/reference/fused_reference.h"
#include "diagrams/arm_config.h"
#include "rigs/arm_rig.h"
#include "study/loop_run.h"

namespace forcesync::diagrams {
namespace {

struct Case {
  Scenario scenario;
  const char* controller;  ///< run.controller
  reference::Scenario ref_scenario;
  reference::Controller ref_controller;
};

std::string CaseName(const testing::TestParamInfo<Case>& info) {
  std::string name =
      std::string(ToString(info.param.scenario)) + "_" + std::string(info.param.controller);
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

class PaperLoopReferenceTest : public testing::TestWithParam<Case> {};

TEST_P(PaperLoopReferenceTest, EveryTickMatchesTheHandFusedLoop) {
  const Case& c = GetParam();
  const reference::FusedResult ref =
      reference::RunFused(reference::PaperCase(c.ref_scenario, c.ref_controller));
  ASSERT_TRUE(ref.metrics.finite);

  ArmConfig config;
  config.loop.scenario = c.scenario;
  config.loop.law = c.controller;
  config.arm.backend = plants::ArmBackend::kClosedForm;
  config.loop.integrator = systems::IntegratorKind::kRk4;
  config.loop.settings.fixed_step = 1e-4;
  config.loop.log_period = config.loop.controller_period;
  const study::RunResult run = study::RunLoop(rigs::ArmRig(), config);
  ASSERT_TRUE(run.status.ok()) << run.status.message;

  const systems::Logger& log = *run.trajectory;
  ASSERT_EQ(static_cast<size_t>(log.num_rows()), ref.t.size());
  const int t_col = log.ColumnIndex("t"), f_col = log.ColumnIndex("f"),
            x_col = log.ColumnIndex("x");
  double worst_f = 0.0, worst_x = 0.0;
  for (int k = 0; k < log.num_rows(); ++k) {
    ASSERT_NEAR(log.at(k, t_col), ref.t[k], 1e-12) << "tick " << k;
    const double df = std::abs(log.at(k, f_col) - ref.f[k]);
    const double dx = std::abs(log.at(k, x_col) - ref.x[k]);
    ASSERT_LE(df, 1e-9) << "f at tick " << k << " (t = " << ref.t[k] << " s)";
    ASSERT_LE(dx, 1e-10) << "x at tick " << k << " (t = " << ref.t[k] << " s)";
    worst_f = std::max(worst_f, df);
    worst_x = std::max(worst_x, dx);
  }
  std::printf("%s/%s: %d ticks, max |df| = %.2e N, max |dx| = %.2e m\n",
              std::string(ToString(c.scenario)).c_str(), c.controller, log.num_rows(), worst_f,
              worst_x);
}

constexpr Case kCases[] = {
    {Scenario::kPointToPoint, "impedance", reference::Scenario::kPointToPoint,
     reference::Controller::kImpedance},
    {Scenario::kPointToPoint, "adaptive", reference::Scenario::kPointToPoint,
     reference::Controller::kAdaptive},
    {Scenario::kPointToPoint, "learning", reference::Scenario::kPointToPoint,
     reference::Controller::kLearning},
    {Scenario::kPointToPoint, "nn", reference::Scenario::kPointToPoint, reference::Controller::kNn},
    {Scenario::kPeriodic, "impedance", reference::Scenario::kPeriodic,
     reference::Controller::kImpedance},
    {Scenario::kPeriodic, "adaptive", reference::Scenario::kPeriodic,
     reference::Controller::kAdaptive},
    {Scenario::kPeriodic, "learning", reference::Scenario::kPeriodic,
     reference::Controller::kLearning},
    {Scenario::kPeriodic, "nn", reference::Scenario::kPeriodic, reference::Controller::kNn},
    {Scenario::kArbitrary, "impedance", reference::Scenario::kArbitrary,
     reference::Controller::kImpedance},
    {Scenario::kArbitrary, "adaptive", reference::Scenario::kArbitrary,
     reference::Controller::kAdaptive},
    {Scenario::kArbitrary, "learning", reference::Scenario::kArbitrary,
     reference::Controller::kLearning},
    {Scenario::kArbitrary, "nn", reference::Scenario::kArbitrary, reference::Controller::kNn},
};
INSTANTIATE_TEST_SUITE_P(AllControllersAllScenarios, PaperLoopReferenceTest,
                         testing::ValuesIn(kCases), CaseName);

}  // namespace
}  // namespace forcesync::diagrams
