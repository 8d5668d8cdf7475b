#include "rigs/wrist_rig.h"

#include <algorithm>
#include <cmath>

#include "config/value_text.h"
#include "diagrams/wrist_controller.h"
#include "diagrams/wrist_world.h"
#include "rigs/wrist_emulation.h"
#include "rigs/wrist_hardware.h"
#include "rigs/wrist_study.h"
#include "study/run_plots.h"

namespace forcesync::rigs {
namespace {

using diagrams::AsWrist;
using diagrams::joint_ports::kAngle;
using diagrams::joint_ports::kAngularVelocity;
using diagrams::joint_ports::kDriveSetpoint;
using diagrams::joint_ports::kExternalTorque;

constexpr double kDegree = diagrams::WristConfig::kDegree;

}  // namespace

std::unique_ptr<diagrams::RigConfig> WristRig::NewConfig() const {
  return std::make_unique<diagrams::WristConfig>();
}

std::unique_ptr<systems::Diagram> WristRig::BuildController(const diagrams::RigConfig& c) const {
  return diagrams::BuildWristController(AsWrist(c));
}

std::unique_ptr<systems::Diagram> WristRig::BuildWorld(const diagrams::RigConfig& c) const {
  return diagrams::BuildWristWorld(AsWrist(c));
}

void WristRig::FillWorldSignals(diagrams::ClosedLoop* loop) const {
  const systems::Diagram& w = *loop->world;
  diagrams::LoopSignals& s = loop->signals;
  s.measured_force = w.GetOutputPort<double>(kExternalTorque);
  // A robot knows no true torque and no intention: its world does not export them.
  const systems::OutputPort<double> true_torque = diagrams::OptionalOutput(w, "true_torque");
  s.force = true_torque.valid() ? true_torque : s.measured_force;
  s.position = diagrams::ScalarSignal::Of(w.GetOutputPort<double>(kAngle));
  s.intention = diagrams::OptionalOutput(w, "intention");
}

study::TrajectoryRoles WristRig::roles() const {
  study::TrajectoryRoles r;
  r.force = "tau";
  r.position = "theta";
  r.velocity = "thetadot";
  r.intention = "theta_h";
  r.command = "xd";
  r.columns = 17;
  return r;
}

void WristRig::AddTrajectoryColumns(const diagrams::ClosedLoop& loop,
                                    const diagrams::RigConfig& config, systems::Logger* log) const {
  const systems::Diagram& c = *loop.controller;
  const systems::Diagram& w = *loop.world;
  const diagrams::LoopSignals& s = loop.signals;
  log->AddPort(w.GetOutputPort<double>(kAngle), "theta");
  log->AddPort(w.GetOutputPort<double>(kAngularVelocity), "thetadot");
  if (s.intention.valid()) log->AddPort(s.intention, "theta_h");
  log->AddPort(s.force, "tau");
  log->AddPort(s.rest_position, "x0");
  log->AddPort(s.command, "xd");
  log->AddPort(c.GetOutputPort<double>("theta_r"), "theta_r");
  log->AddPort(c.GetOutputPort<double>(kDriveSetpoint), "setpoint");
  const systems::OutputPort<double> current = diagrams::OptionalOutput(w, "motor_current");
  if (current.valid()) log->AddPort(current, "current");
  if (s.estimate.valid()) log->AddPort(s.estimate, "", {"xh_hat", "ch_hat", "k1_hat", "k2_hat"});
  log->AddPort(s.filtered_force, "tau_filtered");
  const bool has_true_torque = diagrams::HasOutput(w, "true_torque");
  if (!config.loop.sensor.ideal() || !has_true_torque)
    log->AddPort(s.measured_force, "tau_measured");
}

std::vector<study::MetricDefinition> WristRig::Metrics() const {
  return {{"max_tracking_error", "rad", "max |theta_r - theta|",
           [](const study::RunResult& r) { return r.MaxAbsDifference("theta_r", "theta"); }},
          {"max_abs_current", "A", "max |current|",
           [](const study::RunResult& r) { return r.MaxAbsOfColumns({"current"}); }}};
}

std::vector<study::KnownInstability> WristRig::KnownInstabilities(
    const diagrams::RigConfig& config) const {
  const diagrams::WristConfig& c = AsWrist(config);
  std::vector<study::KnownInstability> out;
  if (c.ModifiedLaws()) return out;
  // §6: at γ = 2.5 the point-to-point run is well behaved; at the per-tick reading γ/dt = 60
  // ĉ_h, k̂1, k̂2 drift negative (the sign slips of (18)): a limit cycle point to point, divergence
  // from the 3rd period in the periodic case.
  constexpr double kLargestDocumentedStableGamma = 2.5;
  const double gamma = c.loop.laws.Number("adaptive.gamma");
  const double continuous_gain = c.loop.law_options.ContinuousGain(gamma, c.loop.controller_period);
  if (c.loop.law == "adaptive" && c.loop.scenario != diagrams::Scenario::kArbitrary &&
      continuous_gain > kLargestDocumentedStableGamma) {
    const bool per_tick = c.loop.law_options.gamma_reading == control::GammaReading::kPerTick;
    out.push_back({"wrist-adaptive-large-gamma",
                   "known instability: adaptive.gamma = " + config::FormatNumber(gamma) +
                       (per_tick ? " per tick (a continuous gain of " +
                                       config::FormatNumber(continuous_gain) + ")"
                                 : std::string()) +
                       " in the " + std::string(diagrams::ToString(c.loop.scenario)) +
                       " case with the paper's laws; the docs show it stable up to a continuous "
                       "gain of 2.5 and, at 60 (0.06 per tick), a limit cycle at the current limit "
                       "point to point and divergence from the 3rd period periodic (c_h, k1, k2 "
                       "estimates drift negative); estimator.c_h_law=corrected with "
                       "robust.boundary_layer=0.05 keeps them bounded",
                   "docs/wrist_experiment.md §6"});
  }
  return out;
}

std::vector<std::string> WristRig::WriteRunPlots(const study::RunResult& result,
                                                 const std::filesystem::path& dir) const {
  using analysis::GnuplotPlot;
  study::RunPlots plots(result, study::RunLabel(*result.config), dir);
  const study::TrajectoryRoles r = roles();
  const double degrees = 1.0 / kDegree;
  if (plots.drawable()) {
    GnuplotPlot angle(plots.title() + ": joint angle and intention");
    auto& a = angle.panel().SetXLabel("t [s]").SetYLabel("θ [°]").SetKey("bottom right");
    a.AddSeries("θ", plots.t(), plots.Column("theta", degrees));
    if (result.HasColumn("theta_h"))
      a.AddSeries("θ_h (intention)", plots.t(), plots.Column("theta_h", degrees),
                  GnuplotPlot::Style::kDashed);
    a.AddSeries("x_d (command)", plots.t(), plots.Column("xd", degrees));
    plots.Add(std::move(angle), "angle.png");
  }
  plots.AddForce(r, "torque.png", "τ", "N m");
  plots.AddEstimates(r, "°", degrees);
  if (plots.drawable() && result.HasColumn("current")) {
    GnuplotPlot drive(plots.title() + ": the drive");
    drive.panel().SetXLabel("t [s]").SetYLabel("i [A]").AddSeries("motor current", plots.t(),
                                                                  plots.Column("current"));
    std::vector<double> err = plots.Column("theta_r");
    const std::vector<double> theta = plots.Column("theta");
    for (size_t i = 0; i < err.size() && i < theta.size(); ++i) err[i] -= theta[i];
    drive.AddPanel()
        .SetXLabel("t [s]")
        .SetYLabel("θ_r − θ [rad]")
        .AddSeries("tracking", plots.t(), err);
    plots.Add(std::move(drive), "drive.png");
  }
  plots.AddStability();
  return plots.Write();
}

const study::StudyDefinition* WristRig::study() const {
  static const WristStudy study;
  return &study;
}

const study::RigHardware* WristRig::hardware() const {
  static const WristHardware hardware;
  return &hardware;
}

const study::RigEmulation* WristRig::emulation() const {
  static const WristEmulation emulation;
  return &emulation;
}

}  // namespace forcesync::rigs
