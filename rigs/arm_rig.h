#pragma once

#include "study/rig_definition.h"

namespace forcesync::rigs {

/// The paper's simulated planar two-link arm (Section 5.1) as a rig (study::RigDefinition):
/// diagrams::ArmConfig (`forcesync keys --rig arm`), BuildArmController against BuildArmWorld (the
/// Simbody or closed-form arm, the limb along x, the sensor model), the trajectory of
/// docs/cli.md (t, x, y, xh, f, x0, xd, q1, q2, q1dot, q2dot, e1, e2, the estimates, upsilon1..3,
/// f_filtered, qd1, qd2, and f_measured with a sensor model), the joint tracking error as its
/// metric, its documented instabilities (docs/controller_recipe.md §9), the run's figures and the
/// study of Section 5.1 (ArmStudy: the six runs, the bounds of docs/equations.md §8, Figs. 4–12).
/// Its robot (ArmHardware: two EPOS2 joints on one bus and the Net F/T at the hand) and that robot
/// emulated (ArmEmulation).
class ArmRig final : public study::RigDefinition {
 public:
  std::string_view name() const override { return "arm"; }
  std::string_view description() const override {
    return "the paper's simulated two-link arm (Section 5.1)";
  }
  std::unique_ptr<diagrams::RigConfig> NewConfig() const override;
  std::unique_ptr<systems::Diagram> BuildController(
      const diagrams::RigConfig& config) const override;
  std::unique_ptr<systems::Diagram> BuildWorld(const diagrams::RigConfig& config) const override;
  void FillWorldSignals(diagrams::ClosedLoop* loop) const override;
  study::TrajectoryRoles roles() const override;
  void AddTrajectoryColumns(const diagrams::ClosedLoop& loop, const diagrams::RigConfig& config,
                            systems::Logger* log) const override;
  /// ẋ of the tip from the logged q, q̇ through the arm's kinematics.
  std::vector<double> InteractionVelocity(const study::RunResult& result) const override;
  /// max_joint_error: max |e1|, |e2| [rad] over the run.
  std::vector<study::MetricDefinition> Metrics() const override;
  /// The laws' estimates and the inner loop's Υ̂.
  std::vector<std::string> EstimateColumns() const override;
  /// Learning past ≈ 36 s; learning with shaper.omega ≥ 40 rad/s at 1 ms or ≥ 30 rad/s at 2 ms;
  /// nn past the 4 s case with shaper.omega ≥ 50 rad/s; an intention out of the arm's reach.
  std::vector<study::KnownInstability> KnownInstabilities(
      const diagrams::RigConfig& config) const override;
  /// position.png, force.png, estimates.png, joint_error.png, inner_parameters.png, lyapunov.png.
  std::vector<std::string> WriteRunPlots(const study::RunResult& result,
                                         const std::filesystem::path& dir) const override;
  const study::StudyDefinition* study() const override;
  const study::RigHardware* hardware() const override;
  const study::RigEmulation* emulation() const override;
};

}  // namespace forcesync::rigs
