#include "emulation/wrist_rig_physics.h"

#include <array>
#include <stdexcept>

namespace forcesync::emulation {

WristRigPhysics::WristRigPhysics(const diagrams::WristConfig& config,
                                 const NetFtAxisMapping& mapping)
    : wrist_(config), mapping_(mapping) {}

devices::DrivePhysics& WristRigPhysics::joint(int i) {
  if (i != 0)
    throw std::out_of_range("WristRigPhysics: joint " + std::to_string(i) + "; the wrist has 1");
  return wrist_;
}

hardware::netft::NetFtWrench WristRigPhysics::SensorWrench() const {
  return mapping_.WrenchOf(wrist_.state().sensor_torque);
}

void WristRigPhysics::LogStart(EmulatorEventLog::Line& line) const {
  line.Number("theta", wrist_.state().angle).Number("theta_h", wrist_.state().intention);
}

void WristRigPhysics::LogState(EmulatorEventLog::Line& line) const {
  const SimulatedWristPhysics::State& s = wrist_.state();
  line.Number("theta", s.angle)
      .Number("thetadot", s.angular_velocity)
      .Number("tau", s.sensor_torque)
      .Number("tau_true", s.true_torque)
      .Number("theta_h", s.intention)
      .Number("current", s.motor_current)
      .Number("voltage", s.motor_voltage)
      .Text("demand", DemandName(s.demand.kind))
      .Number("setpoint", s.demand.value);
}

void WristRigPhysics::LogSensorLoad(EmulatorEventLog::Line& line) const {
  line.Number("tau", wrist_.state().sensor_torque);
}

void WristRigPhysics::LogSensorAxes(EmulatorEventLog::Line& line) const {
  const hardware::netft::NetFtWrench w = SensorWrench();
  const int i = static_cast<int>(mapping_.axis());
  const double value = mapping_.force_axis() ? w.force_N[static_cast<std::size_t>(i)]
                                             : w.torque_Nm[static_cast<std::size_t>(i - 3)];
  line.Number(NetFtAxisMapping::AxisName(mapping_.axis()), value);
}

std::span<const RigPhysics::LiveField> WristRigPhysics::live_fields() const {
  static constexpr std::array<LiveField, 8> kFields = {{{"theta", "rad"},
                                                        {"thetadot", "rad/s"},
                                                        {"tau", "N m"},
                                                        {"tau_true", "N m"},
                                                        {"theta_h", "rad"},
                                                        {"current", "A"},
                                                        {"voltage", "V"},
                                                        {"setpoint", ""}}};
  return kFields;
}

void WristRigPhysics::LiveValues(std::span<double> out) const {
  const SimulatedWristPhysics::State& s = wrist_.state();
  const double values[8] = {s.angle,     s.angular_velocity, s.sensor_torque, s.true_torque,
                            s.intention, s.motor_current,    s.motor_voltage, s.demand.value};
  for (std::size_t i = 0; i < out.size() && i < 8; ++i) out[i] = values[i];
}

}  // namespace forcesync::emulation
