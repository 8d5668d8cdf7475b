// A third rig, defined here and nowhere else: a 1-DoF mass on a spring and a damper, pushed by a
// human limb, under the paper's controller (the outer loop, a shaper, computed force on the
// controller's own model). It is registered like the arm and the wrist, and then simulated, swept
// (4 runs), linearised and watched by the monitors through the same library functions the
// commands call — the test of "a rig is one registration": nothing outside this file knows it.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "control/joint_computed_torque_current.h"
#include "control/joint_measurement_sampler.h"
#include "control/reference_shaper.h"
#include "diagrams/intention_source.h"
#include "diagrams/loop_keys.h"
#include "diagrams/outer_loop.h"
#include "plants/joint_human_limb.h"
#include "study/hardware_run.h"
#include "study/loop_linearization.h"
#include "study/loop_run.h"
#include "study/mpi_session.h"
#include "study/rig_study.h"
#include "study/simulation_run.h"
#include "study/sweep_study.h"
#include "study/usage_error.h"
#include "systems/framework/diagram_builder.h"
#include "tests/support/test_directory.h"

namespace forcesync {
namespace {

using diagrams::RigConfig;

/// m ẍ = u + f_ext − b ẋ − k x. Inputs u, f_ext [N]; outputs x [m], v [m/s]; state (x, v).
class MassSpringDamper final : public systems::LeafSystem {
 public:
  MassSpringDamper(double m, double b, double k, double x0)
      : LeafSystem("mass"), m_(m), b_(b), k_(k) {
    u_ = DeclareInputPort<double>("u");
    f_ = DeclareInputPort<double>("f_ext");
    DeclareContinuousState(Eigen::Vector2d(x0, 0.0), {"x", "v"});
    x_ = DeclareOutputPort<double>(
        "x", [this](const systems::Context& c, double* x) { *x = continuous_state(c)[0]; },
        systems::Feedthrough::None());
    v_ = DeclareOutputPort<double>(
        "v", [this](const systems::Context& c, double* v) { *v = continuous_state(c)[1]; },
        systems::Feedthrough::None());
  }
  void DoCalcTimeDerivatives(const systems::Context& c, std::span<double> d) const override {
    const auto s = continuous_state(c);
    d[0] = s[1];
    d[1] = (EvalInput(c, u_) + EvalInput(c, f_) - b_ * s[1] - k_ * s[0]) / m_;
  }
  double m_, b_, k_;
  systems::InputPort<double> u_, f_;
  systems::OutputPort<double> x_, v_;
};

struct MassConfig final : RigConfig {
  double mass = 2.0, damping = 1.0, spring = 5.0, start = 0.0, target = 0.1;
  // A light impedance model for a light rig: the damping control alone integrates f/c_d with the
  // time constant c_d/k_h = 0.5 s at k_h = 20 N/m.
  MassConfig() {
    loop.integrator = systems::IntegratorKind::kRk4;
    loop.duration = 4.0;
    loop.m_d = 0.1;
    loop.c_d = 10.0;
  }
  std::string_view rig_name() const override { return "mass-spring"; }
  std::unique_ptr<RigConfig> Clone() const override { return std::make_unique<MassConfig>(*this); }
  std::unique_ptr<RigConfig> Defaults() const override { return std::make_unique<MassConfig>(); }
  diagrams::InteractionUnits units() const override { return {}; }
  const config::KeyTable<RigConfig>& Keys() const override {
    static diagrams::KeyTableCache cache([] {
      config::KeyTable<RigConfig> t;
      diagrams::loop_keys::AddRunKeys(&t, "length [s]");
      t.Add(config::NumberKey<RigConfig>("mass.m", "mass [kg]", [](RigConfig& c) -> double& {
              return static_cast<MassConfig&>(c).mass;
            }).Allowed(config::Positive("kg")));
      t.Add(config::NumberKey<RigConfig>("mass.k", "spring [N/m]", [](RigConfig& c) -> double& {
              return static_cast<MassConfig&>(c).spring;
            }).Allowed(config::NonNegative("N/m")));
      diagrams::loop_keys::AddHumanKeys(&t, {});
      diagrams::loop_keys::AddImpedanceKeys(&t, {});
      diagrams::loop_keys::AddLawKeys(&t, {});
      diagrams::loop_keys::AddShaperKey(&t);
      diagrams::loop_keys::AddIntegratorKeys(&t);
      diagrams::loop_keys::AddMonitorKeys(&t, {});
      return t;
    });
    return cache.Get();
  }
  double EffectiveDuration() const override { return loop.duration; }
  double IntentionPeriod() const override { return 4.0; }
  std::string IntentionPeriodSource() const override { return "4 s"; }
  double StartPosition() const override { return start; }
  diagrams::IntentionSpec Intention() const override {
    diagrams::IntentionSpec s;
    s.kind = diagrams::IntentionSpec::Kind::kMinimumJerk;
    s.start = start;
    s.target = target;
    return s;
  }
};

class MassRig final : public study::RigDefinition {
 public:
  std::string_view name() const override { return "mass-spring"; }
  std::string_view description() const override { return "a mass on a spring (a test's rig)"; }
  std::unique_ptr<RigConfig> NewConfig() const override { return std::make_unique<MassConfig>(); }
  std::unique_ptr<systems::Diagram> BuildController(const RigConfig& c) const override {
    const double dt = c.loop.controller_period;
    systems::DiagramBuilder b("controller");
    auto* sensor = b.AddSystem<control::JointMeasurementSampler>("sensor", dt);
    b.ExportInput(sensor->get_external_torque_input(), "force");
    b.ExportInput(sensor->get_angle_input(), "x");
    b.ExportInput(sensor->get_angular_velocity_input(), "v");
    const auto outer =
        diagrams::AddOuterLoop(b, diagrams::OuterLoopSettingsOf(c), sensor->get_force_output(),
                               sensor->get_x_output(), sensor->get_xdot_output());
    diagrams::ExportOuterLoopOutputs(b, outer, sensor->get_force_output(), sensor->get_x_output(),
                                     sensor->get_xdot_output());
    auto* shaper = b.AddSystem<control::ReferenceShaper<1>>("shaper", c.loop.shaper_omega,
                                                            c.StartPosition(), dt);
    b.Connect(outer.x_d, shaper->get_input());
    const auto& m = static_cast<const MassConfig&>(c);
    control::JointComputedTorqueSettings servo{m.mass, m.damping, 1.0, 400.0, 40.0};
    auto* force = b.AddSystem<control::JointComputedTorqueCurrent>("servo", servo);
    b.Connect(shaper->get_position_output(), force->get_position_reference_input());
    b.Connect(shaper->get_velocity_output(), force->get_velocity_reference_input());
    b.Connect(shaper->get_acceleration_output(), force->get_acceleration_reference_input());
    b.Connect(sensor->get_x_output(), force->get_angle_input());
    b.Connect(sensor->get_xdot_output(), force->get_angular_velocity_input());
    b.Connect(sensor->get_force_output(), force->get_external_torque_input());
    b.ExportOutput(force->get_setpoint_output(), "u");
    return b.Build();
  }
  std::unique_ptr<systems::Diagram> BuildWorld(const RigConfig& c) const override {
    const auto& m = static_cast<const MassConfig&>(c);
    systems::DiagramBuilder b("world");
    auto* mass = b.AddSystem<MassSpringDamper>(m.mass, m.damping, m.spring, m.start);
    auto* human = b.AddSystem<plants::JointHumanLimb>(
        "human", plants::JointHumanLimbParameters{
                     c.loop.human.c_h, c.loop.human.k_h, c.loop.human.k1, c.loop.human.k2, {}});
    const auto intention = diagrams::AddIntentionSource(b, c.Intention());
    b.Connect(intention, human->get_intention_input());
    b.Connect(mass->x_, human->get_angle_input());
    b.Connect(mass->v_, human->get_angular_velocity_input());
    b.Connect(human->get_torque_on_joint_output(), mass->f_);
    b.ExportInput(mass->u_, "u");
    b.ExportOutput(human->get_torque_output(), "force");
    b.ExportOutput(mass->x_, "x");
    b.ExportOutput(mass->v_, "v");
    b.ExportOutput(intention, "intention");
    return b.Build();
  }
  void FillWorldSignals(diagrams::ClosedLoop* l) const override {
    l->signals.force = l->signals.measured_force = l->world->GetOutputPort<double>("force");
    l->signals.position = diagrams::ScalarSignal::Of(l->world->GetOutputPort<double>("x"));
    l->signals.intention = l->world->GetOutputPort<double>("intention");
  }
  study::TrajectoryRoles roles() const override { return {"f", "x", "v", "xh", "xd", 12}; }
  void AddTrajectoryColumns(const diagrams::ClosedLoop& l, const RigConfig&,
                            systems::Logger* log) const override {
    log->AddPort(l.world->GetOutputPort<double>("x"), "x");
    log->AddPort(l.world->GetOutputPort<double>("v"), "v");
    log->AddPort(l.signals.intention, "xh");
    log->AddPort(l.signals.force, "f");
    log->AddPort(l.signals.rest_position, "x0");
    log->AddPort(l.signals.command, "xd");
    if (l.signals.estimate.valid())
      log->AddPort(l.signals.estimate, "", {"xh_hat", "ch_hat", "k1_hat", "k2_hat"});
  }
};

const study::RigDefinition& Mass() {
  static const bool registered = [] {
    study::RigRegistry::Global().Register(std::make_unique<MassRig>());
    return true;
  }();
  (void)registered;
  return study::RigRegistry::Global().Get("mass-spring");
}

TEST(ThirdRigTest, SimulatesThroughThePlanAndWritesItsFiles) {
  test::TestDirectory dir("third_rig");
  study::SimulationRequest request;
  // dx̂_h/dt = −γ f = γ k_h (x_h − x): the time constant 1/(γ k_h) = 0.5 s.
  request.config.sets = {"run.controller=adaptive", "monitor.lyapunov=true", "human.k_h=20",
                         "adaptive.gamma=0.1"};
  request.out = dir.path() / "run";
  study::SimulationPlan plan = study::PlanSimulation(Mass(), request);
  const study::RunResult r = study::RunSimulation(plan);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const study::SimulationOutputs o = study::WriteSimulation(plan, r, 0.0);
  EXPECT_TRUE(o.complete()) << o.plot_error << o.trajectory_error;
  EXPECT_EQ(o.summary["rig"], "mass-spring");
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "run/position.png"));
  // The human pulls the mass towards 0.1 m and the law moves the rest position there: the force
  // settles towards zero as on the paper's rigs.
  EXPECT_LT(std::abs(r.force.final_value), 0.5 * r.force.peak_abs);
  EXPECT_NEAR(r.final_position, 0.1, 0.03);
  // The monitors watched Theorem 1 on this rig too.
  EXPECT_TRUE(r.stability.checked);
  EXPECT_EQ(r.stability.theorem, "Theorem 1");
  EXPECT_EQ(r.stability.inequalities.size(), 4u);
  // Theorem 1 assumes a constant intention: judged from the end of the 1 s minimum-jerk move.
  EXPECT_NEAR(r.stability.inequalities[0].start_time, 1.0, 1e-3);
  EXPECT_EQ(r.stability.inequalities[0].intervals, 3000);
}

TEST(ThirdRigTest, SweepsFourRunsFromASweepFileNamingTheRig) {
  Mass();  // registered before a sweep file names it, as a user's program registers its rig
  test::TestDirectory dir("third_rig_sweep");
  std::ofstream(dir.path() / "s.yaml") << "name: mass\nrig: mass-spring\nbase: {run.duration: 2}\n"
                                          "grid:\n  run.controller: [impedance, adaptive]\n"
                                          "  mass.k: [0, 5]\n";
  study::SweepRequest request;
  request.sweep_file = (dir.path() / "s.yaml").string();
  request.out = dir.path() / "out";
  request.threads = 2;
  request.plots = false;
  const study::MpiSession mpi;
  const study::SweepOutcome outcome = study::ExecuteSweep(request, mpi);
  EXPECT_EQ(outcome.total, 4);
  EXPECT_TRUE(outcome.complete);
  EXPECT_EQ(outcome.verdicts[static_cast<size_t>(study::Verdict::kFailed)], 0);
  EXPECT_EQ(outcome.verdicts[static_cast<size_t>(study::Verdict::kDiverged)], 0);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out/results.csv"));
}

TEST(ThirdRigTest, LinearisesAboutItsEquilibrium) {
  std::unique_ptr<RigConfig> config = Mass().NewConfig();
  config->SetValue("run.controller", "impedance");
  config->SetValue("run.duration", "3");
  study::LinearizationOptions options;
  const study::LoopLinearization l = study::LinearizeLoop(Mass(), *config, options);
  EXPECT_EQ(l.kind, study::OperatingPointKind::kEquilibrium);
  EXPECT_TRUE(l.stable()) << l.modes.transversal_radius;
  EXPECT_TRUE(l.at_fixed_point) << l.fixed_point_distance;
  EXPECT_GT(l.map.x0.size(), 2);  // the mass, the filter, the shaper
}

// What it did not define is refused by name, not half-done: it has no study, no robot, no emulator.
TEST(ThirdRigTest, WhatTheRigDoesNotDefineIsRefusedNamingTheRig) {
  EXPECT_EQ(Mass().study(), nullptr);
  try {
    study::PlanStudy(Mass(), study::ResolveConfig(Mass(), study::ConfigRequest{}));
    FAIL() << "planned a study the rig does not have";
  } catch (const study::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("mass-spring"), std::string::npos) << e.what();
  }
  // No robot: a hardware run is refused before anything is read, naming the rigs that have one.
  EXPECT_EQ(Mass().hardware(), nullptr);
  try {
    study::HardwareRequest request;
    request.config_file = "rig.yaml";
    request.out = "out";
    study::PlanHardwareRun(Mass(), request);
    FAIL() << "planned a hardware run of a rig without hardware";
  } catch (const study::UsageError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--rig mass-spring: this rig has no robot to run on"), std::string::npos)
        << what;
    EXPECT_NE(what.find("rigs with hardware: arm, wrist"), std::string::npos) << what;
  }
  // A key of another rig is not one of its keys.
  std::unique_ptr<RigConfig> config = Mass().NewConfig();
  EXPECT_THROW(config->SetValue("arm.backend", "analytic"), std::invalid_argument);
}

}  // namespace
}  // namespace forcesync
