#include "study/emulator_live.h"

namespace forcesync::study {

std::unique_ptr<LiveRun> ServeEmulatorLive(const LiveRequest& request,
                                           emulation::RigEmulator& emulator,
                                           const std::function<void(const std::string&)>& say,
                                           double period) {
  auto live = std::make_unique<LiveRun>(request, nullptr, period, "forcesync emulate");
  if (!live->serving()) return live;
  using Kind = live::LiveField::Kind;
  const int channel = live->AddChannel("/world/state", "forcesync.EmulatedWorld",
                                       {{"theta", Kind::kNumber, "rad"},
                                        {"thetadot", Kind::kNumber, "rad/s"},
                                        {"tau", Kind::kNumber, "N m"},
                                        {"tau_true", Kind::kNumber, "N m"},
                                        {"theta_h", Kind::kNumber, "rad"},
                                        {"current", Kind::kNumber, "A"},
                                        {"voltage", Kind::kNumber, "V"},
                                        {"setpoint", Kind::kNumber, ""}},
                                       period);
  LiveRun* run = live.get();
  emulator.SetWorldObserver([run, channel](const emulation::SimulatedWristPhysics::State& s) {
    const double values[8] = {s.angle,     s.angular_velocity, s.sensor_torque, s.true_torque,
                              s.intention, s.motor_current,    s.motor_voltage, s.demand.value};
    run->Publish(channel, s.time, values);
  });
  live->Start(say);
  return live;
}

}  // namespace forcesync::study
