#include "rigs/wrist_hardware.h"

#include "diagrams/wrist_config.h"
#include "hardware/rig/joint_rig_config.h"
#include "study/run_output.h"

namespace forcesync::rigs {
namespace {

using hardware::rig::JointRigConfig;

/// The EPOS2 joint and the Net F/T of one hardware run.
class JointRigSetup final : public study::HardwareSetup {
 public:
  bool HasKey(std::string_view key) const override { return JointRigConfig::IsKey(key); }
  config::KeyAssignment SetValue(std::string_view key, std::string_view value) override {
    return config_.SetValue(key, value);
  }
  std::vector<config::KeyInfo> KeyInfos() const override { return config_.Keys(); }
  std::vector<std::string> Problems(const diagrams::RigConfig& controller) override {
    const diagrams::WristConfig& c = diagrams::AsWrist(controller);
    config_.SetDriveMode(c.drive_mode);
    config_.period_s = c.loop.controller_period;
    return config_.Problems();
  }
  std::vector<std::string> ReachabilityProblems() const override {
    return hardware::rig::ReachabilityProblems(config_);
  }
  std::string Describe() const override {
    return "EPOS2 on " + config_.can_uri + ", the Net F/T at " + config_.netft_address + " (" +
           std::string(hardware::rig::RigPacingName(config_.pacing)) + " pacing)";
  }
  nlohmann::json KeysJson() const override {
    nlohmann::json j = study::KeyValuesJson(config_.Keys());
    j["epos2.mode"] = std::string(hardware::epos2::Epos2ModeName(config_.drive.mode));
    return j;
  }
  double period() const override { return config_.period_s; }

  void Open() override {
    rig_ = std::make_unique<hardware::rig::JointRig>(config_);
    rig_->Open();
  }
  void Open(std::unique_ptr<hardware::can::CanTransport> bus) override {
    rig_ = std::make_unique<hardware::rig::JointRig>(config_);
    rig_->Open(std::move(bus));
  }
  std::unique_ptr<systems::Diagram> BuildWorld() override { return rig_->BuildWorld(); }
  void AddTrajectoryColumns(const diagrams::ClosedLoop& loop, systems::Logger* log) const override {
    for (const char* name : {"drive_state", "sensor_age", "contact_force"})
      log->AddPort(loop.world->GetOutputPort<double>(name), name);
  }
  hardware::rig::RigRunReport Run(const diagrams::ClosedLoop& loop,
                                  const diagrams::RigConfig& controller, bool reset_fault,
                                  hardware::rig::RigTickObserver* observer,
                                  hardware::realtime::StopRequest* stop) override {
    return rig_->Run(*loop.diagram, controller.StartPosition(), controller.EffectiveDuration(),
                     reset_fault, observer, stop);
  }
  hardware::rig::PreflightReport Preflight(const diagrams::RigConfig& controller, bool reset_fault,
                                           hardware::realtime::StopRequest* stop) override {
    return rig_->Preflight(controller.StartPosition(), reset_fault, stop);
  }
  void Close() override {
    if (rig_) rig_->Close();
  }

 private:
  JointRigConfig config_;
  std::unique_ptr<hardware::rig::JointRig> rig_;
};

}  // namespace

std::unique_ptr<study::HardwareSetup> WristHardware::NewSetup() const {
  return std::make_unique<JointRigSetup>();
}

std::vector<std::string> WristHardware::SetModelTiming(diagrams::RigConfig* config,
                                                       std::optional<double> command_latency,
                                                       const std::string& flag) const {
  diagrams::WristConfig& c = diagrams::AsWrist(*config);
  std::vector<std::string> notes;
  if (c.timing.jitter > 0) {
    notes.push_back(study::Printf("timing.jitter = %g s", c.timing.jitter) +
                    " left out: the prediction is of the constant timing (drive.latency)");
    c.timing.jitter = 0;
  }
  if (!c.timing.from.empty()) {
    notes.push_back("timing.from = " + c.timing.from +
                    " left out: the prediction is of the constant timing (drive.latency)");
    c.timing.from.clear();
  }
  if (command_latency) {
    const double period = c.motion_regulator.period;
    if (!(*command_latency >= 0 && *command_latency < period))
      throw study::UsageError(
          flag +
          study::Printf(": the measured command latency %g s is not in [0, drive.period = %g) s, "
                        "the latencies the constant timing model holds",
                        *command_latency, period));
    c.motion_regulator.offset = *command_latency;
    notes.push_back(
        study::Printf("drive.latency = %g s, the measured command latency", *command_latency));
  }
  return notes;
}

std::vector<study::MarginKey> WristHardware::MarginKeys(const diagrams::RigConfig& config) const {
  return {{"drive.latency", 0.0, 0.999 * diagrams::AsWrist(config).motion_regulator.period, false}};
}

bool WristHardware::IsWorldKey(std::string_view key) const {
  for (const char* prefix : {"human.", "joint.", "motor.", "sensor.", "integrator"})
    if (key.rfind(prefix, 0) == 0) return true;
  return key.rfind("drive.", 0) == 0 && key != "drive.mode";
}

}  // namespace forcesync::rigs
