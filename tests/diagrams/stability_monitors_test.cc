// The Lyapunov monitors (docs/stability_analysis.md, "Lyapunov monitors") on the paper's loop and
// on the idealised perfect-tracking loop: the corrected reading of Theorem 1 holds where tracking
// is perfect and the paper's does not; on the real loop Lemma 2's form holds with the measured
// tracking error while the plain (28) is broken by a reported margin; a broken estimator is caught.

#include "diagrams/stability_monitors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "control/adaptive_estimator.h"
#include "control/intention_law_registry.h"
#include "diagrams/arm_config.h"
#include "diagrams/perfect_tracking_loop.h"
#include "diagrams/wrist_config.h"
#include "rigs/arm_rig.h"
#include "rigs/wrist_rig.h"
#include "study/loop_run.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/gain.h"
#include "systems/simulation/simulator.h"

namespace forcesync::diagrams {
namespace {

const rigs::ArmRig kArm;

const StabilityReport::Inequality& Find(const StabilityReport& r, const std::string& reading,
                                        const std::string& form) {
  for (const auto& in : r.inequalities)
    if (in.reading == reading && in.form == form) return in;
  ADD_FAILURE() << "no inequality " << reading << "/" << form << " in " << r.theorem;
  static const StabilityReport::Inequality none;
  return none;
}

ArmConfig AdaptivePointToPoint(control::CHatLaw law) {
  ArmConfig c;
  c.loop.scenario = Scenario::kPointToPoint;
  c.loop.law = "adaptive";
  c.arm.backend = plants::ArmBackend::kClosedForm;
  c.loop.monitors.lyapunov = true;
  c.loop.law_options.c_h_law = law;
  return c;
}

TEST(StabilityMonitorsTest,
     OnPerfectTrackingTheCorrectedReadingOfTheorem1HoldsAndThePapersDoesNot) {
  for (auto law : {control::CHatLaw::kPaper, control::CHatLaw::kCorrected}) {
    SCOPED_TRACE(law == control::CHatLaw::kPaper ? "paper c_h law" : "corrected c_h law");
    const PerfectTrackingResult r = RunPerfectTrackingCase(AdaptivePointToPoint(law));
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    // x = x_d on every tick — except, with the corrected ĉ_h law, at the ticks where an sgn term of
    // (16) switches and x_d,k(x) jumps across x (no root: the driver keeps the nearer side).
    EXPECT_LT(r.max_tracking_residual, law == control::CHatLaw::kPaper ? 1e-9 : 1e-4);
    EXPECT_EQ(r.stability.theorem, "Theorem 1");
    EXPECT_EQ(r.stability.signals, "sampled");
    const auto& corrected = Find(r.stability, "corrected", "plain");
    const auto& paper = Find(r.stability, "paper", "plain");
    ASSERT_EQ(corrected.intervals, 15000);
    // Every tick interval keeps ΔV1 ≤ −∫f²/k_h (+ tolerance) with the true k's taken as −k/k_h…
    EXPECT_EQ(corrected.violations, 0)
        << "worst " << corrected.worst_margin << " at " << corrected.worst_t_begin;
    EXPECT_TRUE(corrected.cumulative_holds());
    // …and nearly every one breaks it with the printed signs, by a sizeable summed excess.
    EXPECT_GT(paper.violations, paper.intervals * 9 / 10);
    EXPECT_GT(paper.summed_excess, 0.05 * paper.required_decrease);
    for (const auto& b : r.stability.l2_budgets) EXPECT_TRUE(b.holds()) << b.reading;
    EXPECT_TRUE(r.stability.f_converges);
  }
}

TEST(StabilityMonitorsTest, OnTheArmLemma2sFormHoldsAndThePlainBreakIsTheTrackingErrorsShare) {
  const study::RunResult r = study::RunLoop(kArm, AdaptivePointToPoint(control::CHatLaw::kPaper));
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  ASSERT_TRUE(r.stability.checked);
  EXPECT_EQ(r.stability.signals, "continuous");
  const auto& lemma2 = Find(r.stability, "corrected", "lemma2");
  const auto& plain = Find(r.stability, "corrected", "plain");
  const auto& paper = Find(r.stability, "paper", "plain");
  EXPECT_EQ(lemma2.violations, 0) << "worst " << lemma2.worst_margin;
  // The plain (28) misses by the e·f of the shaper lag and the inner loop: some intervals, a
  // summed excess small against the decrease it requires, and ten times the paper reading's less.
  EXPECT_GT(plain.violations, 0);
  EXPECT_GT(plain.summed_excess, 0.0);
  EXPECT_LT(plain.summed_excess, 0.05 * plain.required_decrease);
  EXPECT_EQ(paper.violations, paper.intervals);
  EXPECT_GT(paper.summed_excess, 5.0 * plain.summed_excess);
  EXPECT_TRUE(std::isfinite(plain.first_violation_time));
  // The tracking error is measured, square-integrable and decays; f → 0; states bounded.
  EXPECT_GT(r.stability.e_max, 0.0);
  EXPECT_LT(r.stability.e_l2_squared, 1e-4);
  EXPECT_TRUE(r.stability.e_decays);
  EXPECT_TRUE(r.stability.f_converges);
  EXPECT_TRUE(r.stability.states_bounded);
}

// The adaptive law with the sign of its adaptation reversed (the sampled force negated at the
// estimator's input: dθ̂/dt = +γ φ f instead of −γ φ f, as a wrong sign of γ would give), registered
// as a user's law that claims Theorem 1: the monitors must catch it.
void RegisterReversedAdaptiveLaw() {
  auto& registry = control::IntentionLawRegistry::Global();
  if (registry.Find("reversed_adaptive") != nullptr) return;
  control::IntentionLaw law;
  law.name = "reversed_adaptive";
  law.help = "the adaptive law (18) adapting the wrong way";
  law.theorem = control::LyapunovTheorem::kTheorem1;
  law.gamma_key = "reversed_adaptive.gamma";
  law.keys = {
      control::LawKey::Number("reversed_adaptive.gamma", "its gain", 0.01, config::Positive())};
  law.build = [](systems::DiagramBuilder& b, const control::LawContext& c) {
    control::EstimatorPorts ports = control::PortsOf(*b.AddSystem<control::AdaptiveEstimator>(
        "estimator", c.parameters->Number("reversed_adaptive.gamma"), c.initial, c.period,
        c.options));
    auto* negate = b.AddSystem<primitives::Gain<double>>("reversed_force", -1.0);
    b.Connect(negate->get_output(), *ports.force);
    ports.force = &negate->get_input();
    return ports;
  };
  registry.Register(std::move(law));
}

TEST(StabilityMonitorsTest, AnEstimatorAdaptingTheWrongWayIsFlaggedAndCanStopTheRun) {
  RegisterReversedAdaptiveLaw();
  ArmConfig c = AdaptivePointToPoint(control::CHatLaw::kPaper);
  c.loop.law = "reversed_adaptive";
  const study::RunResult watched = study::RunLoop(kArm, c);
  const auto& lemma2 = Find(watched.stability, "corrected", "lemma2");
  EXPECT_GT(lemma2.violations, 0);
  EXPECT_LT(lemma2.worst_margin, 0.0);
  EXPECT_TRUE(std::isfinite(lemma2.first_violation_time));

  c.loop.monitors.stop = true;
  const study::RunResult stopped = study::RunLoop(kArm, c);
  EXPECT_EQ(stopped.status.outcome, systems::SimulationStatus::Outcome::kStoppedByMonitor);
  EXPECT_NE(stopped.stability.stop_reason.find("Lemma 2"), std::string::npos)
      << stopped.stability.stop_reason;
  EXPECT_LT(stopped.status.time, watched.status.time);
}

TEST(StabilityMonitorsTest, TheIdealisedLoopRefusesAnAdaptingHuman) {
  ArmConfig c = AdaptivePointToPoint(control::CHatLaw::kPaper);
  c.loop.human.adaptation_rate = 0.5;
  try {
    RunPerfectTrackingCase(c);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("human.adaptation_rate"), std::string::npos) << e.what();
  }
}

// On the robot the world has no intention port: the monitors take x_h(t) from the config's
// scenario and θ from human.* (the model) and say so. Where the model is the world (the wrist's
// simulated world, its intention port hidden from the second set of monitors), the model-based
// V is the true one: both sets of monitors, on the same run, report the same statements.
TEST(StabilityMonitorsTest, WithoutAnIntentionPortVIsTheModelsAndLabelledSo) {
  const rigs::WristRig wrist;
  WristConfig c;
  c.loop.law = "adaptive";
  c.loop.monitors.lyapunov = true;
  c.loop.duration = 4.0;
  const ClosedLoop loop = wrist.BuildLoop(c);
  LoopSignals robot = loop.signals;
  robot.intention = {};  // as the robot's world: no x_h
  StabilityMonitors simulated(*loop.diagram, loop.signals, c);
  StabilityMonitors on_robot(*loop.diagram, robot, c);
  systems::SimulatorConfig sim_config;
  sim_config.integrator = c.loop.integrator;
  sim_config.settings = c.loop.settings;
  systems::Simulator simulator(*loop.diagram, sim_config);
  simulated.AttachTo(simulator, 4.0);
  on_robot.AttachTo(simulator, 4.0);
  ASSERT_TRUE(simulator.AdvanceTo(4.0).ok());
  const StabilityReport a = simulated.Report(), b = on_robot.Report();
  EXPECT_EQ(a.model_basis, "simulation");
  EXPECT_EQ(a.measured_basis, "simulation");
  EXPECT_TRUE(a.basis_note.empty());
  EXPECT_EQ(b.model_basis, "model");
  EXPECT_EQ(b.measured_basis, "measured");
  EXPECT_NE(b.basis_note.find("model's intention"), std::string::npos) << b.basis_note;
  EXPECT_EQ(b.theorem, "Theorem 1");
  ASSERT_EQ(a.inequalities.size(), b.inequalities.size());
  for (size_t i = 0; i < a.inequalities.size(); ++i) {
    SCOPED_TRACE(a.inequalities[i].name);
    EXPECT_GT(b.inequalities[i].intervals, 0);
    EXPECT_EQ(a.inequalities[i].intervals, b.inequalities[i].intervals);
    EXPECT_EQ(a.inequalities[i].violations, b.inequalities[i].violations);
    EXPECT_NEAR(a.inequalities[i].v_final, b.inequalities[i].v_final,
                1e-12 * std::abs(a.inequalities[i].v_final));
  }
  EXPECT_EQ(a.e_l2_squared, b.e_l2_squared);
  EXPECT_TRUE(b.states_bounded);
  ASSERT_EQ(b.estimate_final.size(), 4u);
  EXPECT_NE(b.estimate_final[0], 0.0);  // x̂_h moved towards the intention
  EXPECT_EQ(b.estimate_initial, a.estimate_initial);
}

// Theorem 3's ideal weights need a first pass of the same run: not on the robot.
TEST(StabilityMonitorsTest, WithoutAnIntentionPortTheorem3IsNotChecked) {
  const rigs::WristRig wrist;
  WristConfig c;
  c.loop.law = "nn";
  c.loop.monitors.lyapunov = true;
  const ClosedLoop loop = wrist.BuildLoop(c);
  LoopSignals robot = loop.signals;
  robot.intention = {};
  StabilityMonitors on_robot(*loop.diagram, robot, c);
  EXPECT_FALSE(on_robot.NeedsFirstPass());
  const StabilityReport r = on_robot.Report();
  EXPECT_TRUE(r.theorem.empty());
  EXPECT_NE(r.not_checked.find("first pass"), std::string::npos) << r.not_checked;
}

}  // namespace
}  // namespace forcesync::diagrams
