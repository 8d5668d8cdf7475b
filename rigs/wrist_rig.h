#pragma once

#include "study/rig_definition.h"

namespace forcesync::rigs {

/// The paper's experiment (Section 5.2) as a rig (study::RigDefinition): one wrist joint in joint
/// space (θ [rad], τ [N m]), diagrams::WristConfig (`forcesync keys --rig wrist`),
/// BuildWristController against BuildWristWorld (a geared motor, the simulated EPOS2's cascaded
/// loops, the hand, the torque sensor) or against the robot (WristHardware: the EPOS2 and the Net
/// F/T through hardware/rig) or the rig emulator (WristEmulation). Its trajectory: t, theta,
/// thetadot, theta_h, tau, x0, xd, theta_r, setpoint, current, the estimates, tau_filtered,
/// tau_measured; its metrics: max_tracking_error [rad] (how well the drive follows θ_r),
/// max_abs_current [A]; its instability (docs/wrist_experiment.md §6); its figures (degrees); the
/// study of Section 5.2 (WristStudy).
class WristRig final : public study::RigDefinition {
 public:
  std::string_view name() const override { return "wrist"; }
  std::string_view description() const override {
    return "the experiment's wrist joint and EPOS2 drive (Section 5.2)";
  }
  std::unique_ptr<diagrams::RigConfig> NewConfig() const override;
  std::unique_ptr<systems::Diagram> BuildController(
      const diagrams::RigConfig& config) const override;
  std::unique_ptr<systems::Diagram> BuildWorld(const diagrams::RigConfig& config) const override;
  void FillWorldSignals(diagrams::ClosedLoop* loop) const override;
  study::TrajectoryRoles roles() const override;
  void AddTrajectoryColumns(const diagrams::ClosedLoop& loop, const diagrams::RigConfig& config,
                            systems::Logger* log) const override;
  std::vector<study::MetricDefinition> Metrics() const override;
  /// The adaptive law with adaptive.gamma > 2.5 point to point or periodic.
  std::vector<study::KnownInstability> KnownInstabilities(
      const diagrams::RigConfig& config) const override;
  /// angle.png, torque.png, estimates.png, drive.png (with a current), lyapunov.png.
  std::vector<std::string> WriteRunPlots(const study::RunResult& result,
                                         const std::filesystem::path& dir) const override;
  const study::StudyDefinition* study() const override;
  const study::RigHardware* hardware() const override;
  const study::RigEmulation* emulation() const override;
};

}  // namespace forcesync::rigs
