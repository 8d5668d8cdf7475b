#pragma once

#include <memory>

#include "emulation/netft_axis_mapping.h"
#include "emulation/rig_physics.h"
#include "emulation/simulated_wrist_physics.h"

namespace forcesync::emulation {

/// The wrist's world as a RigEmulator's RigPhysics: one joint, SimulatedWristPhysics itself (the
/// world of `simulate --rig wrist`, stepped by the one EPOS2 node), and the Net F/T box on the
/// wrist as NetFtAxisMapping places it (the sensed torque τ on one axis: netft.axis, netft.sign,
/// netft.lever_arm). Log fields: "start" θ, θ_h; "state" θ, θ̇, τ (as measured and true), θ_h,
/// current, voltage, the demand and its setpoint; "rdt-bias" τ; "rdt-records" the mapped axis.
/// Live fields theta, thetadot, tau, tau_true, theta_h, current, voltage, setpoint.
class WristRigPhysics final : public RigPhysics {
 public:
  /// Builds the world (std::invalid_argument / systems::ParameterError naming the key).
  WristRigPhysics(const diagrams::WristConfig& config, const NetFtAxisMapping& mapping);

  int joints() const override { return 1; }
  devices::DrivePhysics& joint(int i) override;
  void Start() override { wrist_.Start(); }
  bool started() const override { return wrist_.started(); }
  double time() const override { return wrist_.state().time; }
  const systems::SimulationStatus& status() const override { return wrist_.status(); }
  const plants::Epos2MotionRegulatorSettings& regulator() const override {
    return wrist_.config().motion_regulator;
  }
  hardware::netft::NetFtWrench SensorWrench() const override;
  void LogStart(EmulatorEventLog::Line& line) const override;
  void LogState(EmulatorEventLog::Line& line) const override;
  void LogSensorLoad(EmulatorEventLog::Line& line) const override;
  void LogSensorAxes(EmulatorEventLog::Line& line) const override;
  std::span<const LiveField> live_fields() const override;
  void LiveValues(std::span<double> out) const override;

  const SimulatedWristPhysics& wrist() const { return wrist_; }

 private:
  SimulatedWristPhysics wrist_;
  NetFtAxisMapping mapping_;
};

}  // namespace forcesync::emulation
