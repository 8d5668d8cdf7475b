#include "rigs/arm_hardware.h"

#include "diagrams/arm_config.h"
#include "hardware/rig/arm_rig_config.h"
#include "study/run_output.h"

namespace forcesync::rigs {
namespace {

using hardware::rig::ArmRigConfig;

/// The arm's two EPOS2 joints and the Net F/T at its hand, for one hardware run.
class ArmRigSetup final : public study::HardwareSetup {
 public:
  bool HasKey(std::string_view key) const override { return ArmRigConfig::IsKey(key); }
  config::KeyAssignment SetValue(std::string_view key, std::string_view value) override {
    return config_.SetValue(key, value);
  }
  std::vector<config::KeyInfo> KeyInfos() const override { return config_.Keys(); }
  std::vector<std::string> Problems(const diagrams::RigConfig& controller) override {
    const diagrams::ArmConfig& c = diagrams::AsArm(controller);
    config_.rig.period_s = c.loop.controller_period;
    config_.geometry = {c.arm.parameters.l1, c.arm.parameters.l2};
    start_ = {c.arm.initial_q[0], c.arm.initial_q[1]};
    return config_.Problems();
  }
  std::vector<std::string> ReachabilityProblems() const override {
    return hardware::rig::ReachabilityProblems(config_.rig);
  }
  std::string Describe() const override {
    return "two EPOS2 (nodes " + std::to_string(config_.joints[0].drive.node_id) + ", " +
           std::to_string(config_.joints[1].drive.node_id) + ") on " + config_.rig.can_uri +
           ", the Net F/T at the hand at " + config_.rig.netft_address + " (" +
           std::string(hardware::rig::RigPacingName(config_.rig.pacing)) + " pacing)";
  }
  nlohmann::json KeysJson() const override { return study::KeyValuesJson(config_.Keys()); }
  double period() const override { return config_.rig.period_s; }

  void Open() override {
    rig_ = std::make_unique<hardware::rig::JointRig>(config_.rig, config_.Mechanics());
    rig_->Open();
  }
  void Open(std::unique_ptr<hardware::can::CanTransport> bus) override {
    rig_ = std::make_unique<hardware::rig::JointRig>(config_.rig, config_.Mechanics());
    rig_->Open(std::move(bus));
  }
  std::unique_ptr<systems::Diagram> BuildWorld() override { return rig_->BuildWorld(); }
  void AddTrajectoryColumns(const diagrams::ClosedLoop& loop, systems::Logger* log) const override {
    const systems::Diagram& w = *loop.world;
    log->AddPort(w.GetOutputPort<Eigen::Vector2d>("drive_state"), "",
                 {"drive_state1", "drive_state2"});
    log->AddPort(w.GetOutputPort<Eigen::Vector2d>("motor_current"), "", {"current1", "current2"});
    log->AddPort(w.GetOutputPort<Eigen::Vector2d>("hand_force"), "", {"Fx", "Fy"});
    for (const char* name : {"sensor_age", "contact_force"})
      log->AddPort(w.GetOutputPort<double>(name), name);
  }
  hardware::rig::RigRunReport Run(const diagrams::ClosedLoop& loop,
                                  const diagrams::RigConfig& controller, bool reset_fault,
                                  hardware::rig::RigTickObserver* observer,
                                  hardware::realtime::StopRequest* stop) override {
    return rig_->Run(*loop.diagram, start_, controller.EffectiveDuration(), reset_fault, observer,
                     stop);
  }
  hardware::rig::PreflightReport Preflight(const diagrams::RigConfig&, bool reset_fault,
                                           hardware::realtime::StopRequest* stop) override {
    return rig_->Preflight(start_, reset_fault, stop);
  }
  void Close() override {
    if (rig_) rig_->Close();
  }

 private:
  ArmRigConfig config_;
  std::array<double, 2> start_{0.0, 0.0};  // the controller's arm.q1, arm.q2 [rad]
  std::unique_ptr<hardware::rig::JointRig> rig_;
};

}  // namespace

std::unique_ptr<study::HardwareSetup> ArmHardware::NewSetup() const {
  return std::make_unique<ArmRigSetup>();
}

std::vector<std::string> ArmHardware::SetModelTiming(diagrams::RigConfig* config,
                                                     std::optional<double> command_latency,
                                                     const std::string& flag) const {
  if (command_latency)
    throw study::UsageError(flag +
                            ": the arm's simulated model has no command latency to set (its "
                            "controller commands the joint torques at the tick)");
  diagrams::ArmConfig& c = diagrams::AsArm(*config);
  if (c.arm.backend == plants::ArmBackend::kClosedForm) return {};
  c.arm.backend = plants::ArmBackend::kClosedForm;
  return {
      "arm.backend = analytic: the prediction linearises the closed-form arm (the Simbody "
      "arm's equations, to ~1e-13, and the arm the emulator plays)"};
}

bool ArmHardware::IsWorldKey(std::string_view key) const {
  for (const char* prefix : {"human.", "sensor.", "integrator."})
    if (key.rfind(prefix, 0) == 0) return true;
  return key == "arm.backend";
}

}  // namespace forcesync::rigs
