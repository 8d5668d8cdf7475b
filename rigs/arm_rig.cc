#include "rigs/arm_rig.h"

#include <algorithm>
#include <cmath>

#include "config/value_text.h"
#include "diagrams/arm_controller.h"
#include "diagrams/arm_world.h"
#include "plants/two_link_arm_model.h"
#include "rigs/arm_emulation.h"
#include "rigs/arm_hardware.h"
#include "rigs/arm_study.h"
#include "study/run_plots.h"

namespace forcesync::rigs {
namespace {

using config::FormatNumber;
using diagrams::AsArm;

}  // namespace

std::unique_ptr<diagrams::RigConfig> ArmRig::NewConfig() const {
  return std::make_unique<diagrams::ArmConfig>();
}

std::unique_ptr<systems::Diagram> ArmRig::BuildController(const diagrams::RigConfig& c) const {
  return diagrams::BuildArmController(AsArm(c));
}

std::unique_ptr<systems::Diagram> ArmRig::BuildWorld(const diagrams::RigConfig& c) const {
  return diagrams::BuildArmWorld(AsArm(c));
}

void ArmRig::FillWorldSignals(diagrams::ClosedLoop* loop) const {
  const systems::Diagram& w = *loop->world;
  diagrams::LoopSignals& s = loop->signals;
  s.measured_force = w.GetOutputPort<double>(diagrams::arm_ports::kInteractionForce);
  const systems::OutputPort<double> true_force = diagrams::OptionalOutput(w, "true_force");
  s.force = true_force.valid() ? true_force : s.measured_force;
  s.position = diagrams::ScalarSignal::Of(
      w.GetOutputPort<Eigen::Vector2d>(diagrams::arm_ports::kTipPosition), 0);
  s.intention = diagrams::OptionalOutput(w, "intention");
}

study::TrajectoryRoles ArmRig::roles() const {
  study::TrajectoryRoles r;
  r.force = "f";
  r.position = "x";
  r.velocity = "";  // computed from q, q̇ (InteractionVelocity)
  r.intention = "xh";
  r.command = "xd";
  r.columns = 24;
  return r;
}

void ArmRig::AddTrajectoryColumns(const diagrams::ClosedLoop& loop,
                                  const diagrams::RigConfig& config, systems::Logger* log) const {
  const systems::Diagram& c = *loop.controller;
  const systems::Diagram& w = *loop.world;
  const diagrams::LoopSignals& s = loop.signals;
  log->AddPort(w.GetOutputPort<Eigen::Vector2d>(diagrams::arm_ports::kTipPosition), "", {"x", "y"});
  if (s.intention.valid()) log->AddPort(s.intention, "xh");
  log->AddPort(s.force, "f");
  log->AddPort(s.rest_position, "x0");
  log->AddPort(s.command, "xd");
  log->AddPort(w.GetOutputPort<Eigen::Vector4d>(diagrams::arm_ports::kJointState), "",
               {"q1", "q2", "q1dot", "q2dot"});
  log->AddPort(c.GetOutputPort<Eigen::Vector2d>("joint_error"), "", {"e1", "e2"});
  if (s.estimate.valid()) log->AddPort(s.estimate, "", {"xh_hat", "ch_hat", "k1_hat", "k2_hat"});
  const systems::OutputPort<Eigen::VectorXd> upsilon =
      c.GetOutputPort<Eigen::VectorXd>("upsilon_hat");
  std::vector<std::string> names;
  for (int i = 0; i < upsilon.base().size(); ++i)
    names.push_back("upsilon" + std::to_string(i + 1));
  log->AddPort(upsilon, "", names);
  log->AddPort(s.filtered_force, "f_filtered");
  log->AddPort(c.GetOutputPort<Eigen::Vector2d>("q_d"), "", {"qd1", "qd2"});
  if (!config.loop.sensor.ideal()) log->AddPort(s.measured_force, "f_measured");
}

std::vector<double> ArmRig::InteractionVelocity(const study::RunResult& r) const {
  const std::vector<double> q1 = r.Column("q1"), q2 = r.Column("q2"), q1d = r.Column("q1dot"),
                            q2d = r.Column("q2dot");
  const plants::TwoLinkArmModel arm(AsArm(*r.config).arm.parameters);
  std::vector<double> xdot(q1.size());
  for (size_t i = 0; i < q1.size(); ++i)
    xdot[i] = arm.TipVelocity(Eigen::Vector2d(q1[i], q2[i]), Eigen::Vector2d(q1d[i], q2d[i]))[0];
  return xdot;
}

std::vector<study::MetricDefinition> ArmRig::Metrics() const {
  return {{"max_joint_error", "rad", "max joint error", [](const study::RunResult& r) {
             return r.MaxAbsOfColumns({"e1", "e2"});
           }}};
}

std::vector<std::string> ArmRig::EstimateColumns() const {
  return {"xh_hat", "ch_hat", "k1_hat", "k2_hat", "upsilon1", "upsilon2", "upsilon3"};
}

std::vector<study::KnownInstability> ArmRig::KnownInstabilities(
    const diagrams::RigConfig& config) const {
  const diagrams::ArmConfig& c = AsArm(config);
  std::vector<study::KnownInstability> out;
  const bool paper_laws = !c.ModifiedLaws();
  const double duration = c.EffectiveDuration();
  const double dt = c.loop.controller_period;
  const double omega = c.loop.shaper_omega;
  if (paper_laws && c.loop.law == "learning") {
    // §9 "Where it breaks": the sgn terms of (16) chatter and drive the leak-free inner-loop
    // adaptation (7) into drift; at the defaults the joint error grows from ≈ 36 s.
    constexpr double kLearningHorizon = 36.0;
    if (duration > kLearningHorizon)
      out.push_back(
          {"arm-learning-long-run",
           "known instability: run.duration = " + FormatNumber(duration) +
               " s with the learning law; the docs show learning runs diverging past ≈ 36 s "
               "(the joint error grows from ≈ 36 s, CVODE fails at ≈ 45 s, rk4 gives NaN at "
               "52.5 s): the sgn terms of (16) drive the leak-free inner-loop adaptation (7) "
               "into drift",
           "docs/controller_recipe.md §9; docs/equations.md §8"});
    const bool fast_shaper_1ms = dt <= 1.5e-3 && omega >= 40.0;
    const bool fast_shaper_2ms = dt >= 2e-3 && omega >= 30.0;
    if (fast_shaper_1ms || fast_shaper_2ms)
      out.push_back({"arm-learning-fast-shaper",
                     "known instability: shaper.omega = " + FormatNumber(omega) +
                         " rad/s at controller.period = " + FormatNumber(dt) +
                         " s with the learning law; the docs show it diverging within the 20 s "
                         "window from 40 rad/s at 1 ms and from 30 rad/s at 2 ms sampling (on "
                         "the edge at 40 rad/s, 1 ms)",
                     "docs/controller_recipe.md §9"});
  }
  // Not an instability of the laws, but a run the docs show to end early: the limb pulls the arm
  // towards an intention it cannot reach, and the IK fails at the workspace boundary.
  if (c.loop.intention_csv.empty()) {
    const double l1 = c.arm.parameters.l1, l2 = c.arm.parameters.l2;
    const double q1 = c.arm.initial_q[0], q2 = c.arm.initial_q[1];
    const double y = l1 * std::sin(q1) + l2 * std::sin(q1 + q2);  // the controller holds y
    const double reach = std::sqrt(std::max(0.0, (l1 + l2) * (l1 + l2) - y * y));
    const double far = c.loop.scenario == diagrams::Scenario::kPointToPoint
                           ? std::abs(c.target)
                           : std::abs(c.mean) + std::abs(c.amplitude);
    if (far >= reach)
      out.push_back({"arm-intention-out-of-reach",
                     "known failure: the intention reaches |x| = " + FormatNumber(far) +
                         " m, beyond the arm's reach of " + FormatNumber(reach) +
                         " m at y = " + FormatNumber(y) +
                         " m: the limb pulls the arm to its workspace boundary, where the "
                         "inverse kinematics (or the integrator) fails and the run stops",
                     "docs/controller_recipe.md §4 (stage 5)"});
  }
  if (paper_laws && c.loop.law == "nn" && omega >= 50.0 && duration > 4.0)
    out.push_back({"arm-nn-fast-shaper-long-run",
                   "known instability: shaper.omega = " + FormatNumber(omega) +
                       " rad/s with the network law over " + FormatNumber(duration) +
                       " s; the docs show its 12 s run diverging at 50 rad/s (the 4 s case "
                       "stays bounded)",
                   "docs/controller_recipe.md §9"});
  return out;
}

std::vector<std::string> ArmRig::WriteRunPlots(const study::RunResult& result,
                                               const std::filesystem::path& dir) const {
  using analysis::GnuplotPlot;
  study::RunPlots plots(result, study::RunLabel(*result.config), dir);
  const study::TrajectoryRoles r = roles();
  plots.AddPosition(r, "position.png", "position", "m");
  plots.AddForce(r, "force.png", "f", "N");
  plots.AddEstimates(r, "m");
  if (plots.drawable()) {
    GnuplotPlot joint(plots.title() + ": joint tracking error");
    joint.panel()
        .SetXLabel("t [s]")
        .SetYLabel("e [rad]")
        .AddSeries("e1", plots.t(), plots.Column("e1"))
        .AddSeries("e2", plots.t(), plots.Column("e2"));
    plots.Add(std::move(joint), "joint_error.png");
    GnuplotPlot inner(plots.title() + ": inner-loop parameter estimates Υ̂");
    auto& panel = inner.panel().SetXLabel("t [s]").SetYLabel("Υ̂");
    for (int i = 1; result.HasColumn("upsilon" + std::to_string(i)); ++i)
      panel.AddSeries("Υ̂" + std::to_string(i), plots.t(),
                      plots.Column("upsilon" + std::to_string(i)));
    if (!panel.series().empty()) plots.Add(std::move(inner), "inner_parameters.png");
  }
  plots.AddStability();
  return plots.Write();
}

const study::StudyDefinition* ArmRig::study() const {
  static const ArmStudy study;
  return &study;
}

const study::RigHardware* ArmRig::hardware() const {
  static const ArmHardware hardware;
  return &hardware;
}

const study::RigEmulation* ArmRig::emulation() const {
  static const ArmEmulation emulation;
  return &emulation;
}

}  // namespace forcesync::rigs
