// State snapshots of the paper's loop: a clone continues bit-identically under every integrator,
// and a finite-difference perturbation of the dynamic-state vector followed by a restore
// reproduces the unperturbed run exactly.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "diagrams/arm_config.h"
#include "rigs/arm_rig.h"
#include "systems/simulation/simulator.h"

namespace forcesync::diagrams {
namespace {

const rigs::ArmRig kArm;

ArmConfig PeriodicLearning(systems::IntegratorKind integrator) {
  ArmConfig config;
  config.loop.scenario = Scenario::kPeriodic;
  config.loop.law = "learning";
  config.loop.integrator = integrator;
  return config;
}

systems::SimulatorConfig SimulatorConfigOf(const ArmConfig& config) {
  systems::SimulatorConfig s;
  s.integrator = config.loop.integrator;
  s.settings = config.loop.settings;
  return s;
}

class PaperLoopSnapshotTest : public testing::TestWithParam<systems::IntegratorKind> {};

TEST_P(PaperLoopSnapshotTest, ACloneContinuesBitIdentically) {
  const ArmConfig config = PeriodicLearning(GetParam());
  const ClosedLoop loop = kArm.BuildLoop(config);
  systems::Simulator original(*loop.diagram, SimulatorConfigOf(config));
  systems::Logger first(1e-3);
  kArm.AddTrajectoryColumns(loop, config, &first);
  original.AddLogger(&first);
  ASSERT_TRUE(original.AdvanceTo(4.5).ok());  // inside the second learning period
  ASSERT_TRUE(original.context().EventsDoneAt(4.5));

  systems::Simulator copy(*loop.diagram, original.context().Clone(), SimulatorConfigOf(config));
  systems::Logger second(1e-3);
  kArm.AddTrajectoryColumns(loop, config, &second);
  copy.AddLogger(&second);
  ASSERT_TRUE(original.AdvanceTo(5.5).ok());
  ASSERT_TRUE(copy.AdvanceTo(5.5).ok());

  // The copy logs (4.5, 5.5]: the row at 4.5 was the original's (the instant was done).
  ASSERT_EQ(second.num_rows(), 1000);
  const int offset = first.num_rows() - second.num_rows();
  ASSERT_EQ(first.at(offset, 0), second.at(0, 0));
  for (int r = 0; r < second.num_rows(); ++r)
    for (int c = 0; c < second.num_columns(); ++c)
      ASSERT_EQ(first.at(offset + r, c), second.at(r, c))
          << second.column_names()[c] << " at t = " << second.at(r, 0);
  EXPECT_EQ(original.context().GetDynamicState(), copy.context().GetDynamicState());
  EXPECT_EQ(original.context().cache(), copy.context().cache());
}

TEST_P(PaperLoopSnapshotTest, PerturbingAndRestoringTheDynamicStateReproducesTheRun) {
  const ArmConfig config = PeriodicLearning(GetParam());
  const ClosedLoop loop = kArm.BuildLoop(config);
  systems::Simulator run(*loop.diagram, SimulatorConfigOf(config));
  const double t0 = 4.2, t1 = 4.2 + 0.05;
  ASSERT_TRUE(run.AdvancePendingTo(t0).ok());
  ASSERT_FALSE(run.context().EventsDoneAt(t0));  // the tick at t0 is still to come
  const std::unique_ptr<systems::Context> at_t0 = run.context().Clone();
  const Eigen::VectorXd x0 = run.context().GetDynamicState();

  // The unperturbed one-tick-map image over 50 ticks, from a fresh simulator on the snapshot.
  systems::Simulator reference(*loop.diagram, at_t0->Clone(), SimulatorConfigOf(config));
  ASSERT_TRUE(reference.AdvancePendingTo(t1).ok());
  const Eigen::VectorXd x1 = reference.context().GetDynamicState();

  // Central differences in a few entries, then the state restored in place.
  const std::vector<std::string> names = run.context().DynamicStateNames();
  const std::vector<std::string> perturbed = {"world/arm.q1", "controller/shaper.X_r[0]",
                                              "controller/estimator.c_h_hat",
                                              "controller/inner_loop.upsilon_hat[2]"};
  for (const std::string& name : perturbed) {
    const auto it = std::find(names.begin(), names.end(), name);
    ASSERT_NE(it, names.end()) << name;
    const int i = static_cast<int>(it - names.begin());
    for (double h : {1e-6, -1e-6}) {
      Eigen::VectorXd x = x0;
      x[i] += h;
      run.context().SetDynamicState(x);
      run.context().SetTime(t0);
      run.Initialize();
      ASSERT_TRUE(run.AdvancePendingTo(t1).ok());
      EXPECT_NE(run.context().GetDynamicState(), x1) << name << " had no effect";
    }
  }
  run.context().SetDynamicState(x0);
  run.context().SetTime(t0);
  run.Initialize();
  ASSERT_TRUE(run.AdvancePendingTo(t1).ok());
  EXPECT_EQ(run.context().GetDynamicState(), x1);
}

std::string KindName(const testing::TestParamInfo<systems::IntegratorKind>& info) {
  std::string name(systems::IntegratorKindName(info.param));
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(EveryIntegrator, PaperLoopSnapshotTest,
                         testing::Values(systems::IntegratorKind::kCvodeAdams,
                                         systems::IntegratorKind::kCvodeBdf,
                                         systems::IntegratorKind::kDopri5,
                                         systems::IntegratorKind::kRk4),
                         KindName);

TEST(PaperLoopStateTest, TheDiscreteStateIsTheDynamicStateOnly) {
  ArmConfig config;  // point-to-point, adaptive
  const ClosedLoop loop = kArm.BuildLoop(config);
  auto context = loop.diagram->CreateDefaultContext();
  // Estimator θ̂ (4), impedance filter (2), shaper (4), inner-loop Υ̂ (3); the samples, held
  // outputs and the filters' Φ, Γ are in the cache.
  EXPECT_EQ(context->discrete_state().size(), 13);
  EXPECT_EQ(context->continuous_state().size(), 4);
  EXPECT_GT(context->cache().size(), 40);
  const std::vector<std::string> names = context->DynamicStateNames();
  EXPECT_EQ(names.front(), "world/arm.q1");
  EXPECT_NE(std::find(names.begin(), names.end(), "controller/estimator.x_h_hat"), names.end());
}

}  // namespace
}  // namespace forcesync::diagrams
