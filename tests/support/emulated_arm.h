#pragma once

// The arm's devices in-process, for the tests of hardware/world's arm blocks: two EPOS2 node
// emulators (IdealJointPhysics each, in threads of their own) on one hardware::can::VirtualCanBus
// with a CanOpenMaster and two opened Epos2Drive (nodes 1 and 2, both in one mode, the units of
// examples/rigs/emulated_arm.yaml), and a Net F/T box emulator on 127.0.0.1 streaming one fixed
// wrench to a NetFtClient read by a JointTorqueSensor (the arm's mapping: T_z, sign +1). Header
// only: a test that includes it links forcesync_emulation_devices and forcesync_hardware_world.

#include <array>
#include <chrono>
#include <memory>
#include <numbers>
#include <thread>

#include "emulation/devices/epos2_node_emulator.h"
#include "emulation/devices/ideal_joint_physics.h"
#include "emulation/devices/netft_box_emulator.h"
#include "hardware/can/virtual_can_bus.h"
#include "hardware/canopen/canopen_master.h"
#include "hardware/epos2/epos2_drive.h"
#include "hardware/netft/netft_client.h"
#include "hardware/world/joint_torque_sensor.h"
#include "systems/framework/event_executor.h"

namespace forcesync::test {

/// The units of each of the arm's joints: 500 lines, N = 50, k_t = 0.0259 N m/A, η = 0.8
/// (η N k_t = 1.036 N m/A).
inline hardware::epos2::Epos2UnitConfig ArmJointUnits() {
  return {.encoder_lines_per_revolution = 500,
          .gear_ratio = 50,
          .invert_direction = false,
          .torque_constant_nm_per_a = 0.0259,
          .gear_efficiency = 0.8};
}

/// An opened drive's config for node `node_id` in `mode` (no bus traffic until Configure()).
inline hardware::epos2::Epos2Config ArmDriveConfig(int node_id, hardware::epos2::Epos2Mode mode) {
  hardware::epos2::Epos2Config c;
  c.node_id = static_cast<std::uint8_t>(node_id);
  c.mode = mode;
  c.units = ArmJointUnits();
  c.continuous_current_limit_a = 2.0;
  c.output_current_limit_a = 4.0;
  c.max_following_error_rad = 0.2;
  c.max_velocity_rad_s = 5.0;
  c.drive_heartbeat_timeout = std::chrono::milliseconds(500);
  c.master_heartbeat_timeout = std::chrono::milliseconds(500);
  c.state_transition_timeout = std::chrono::milliseconds(3000);
  return c;
}

/// Two emulated EPOS2 joints on one bus with their opened drives, enabled, at the paper's start
/// pose q = (−π/3, 2π/3) unless told otherwise.
class EmulatedArmJoints {
 public:
  using Clock = std::chrono::steady_clock;

  explicit EmulatedArmJoints(hardware::epos2::Epos2Mode mode,
                             std::array<double, 2> q0 = {-std::numbers::pi / 3.0,
                                                         2.0 * std::numbers::pi / 3.0})
      : physics_{emulation::devices::IdealJointPhysics(Physics(q0[0])),
                 emulation::devices::IdealJointPhysics(Physics(q0[1]))},
        node_ends_{bus_.Connect("epos2-1"), bus_.Connect("epos2-2")},
        master_end_(bus_.Connect("master")),
        master_(*master_end_, {.node_id = 0x7F,
                               .heartbeat_period = std::chrono::milliseconds(10),
                               .sdo_timeout = std::chrono::milliseconds(1000)}) {
    for (int j = 0; j < 2; ++j) {
      emulators_[j] = std::make_unique<emulation::devices::Epos2NodeEmulator>(
          *node_ends_[j],
          emulation::devices::Epos2EmulatorConfig{.node_id = static_cast<std::uint8_t>(j + 1),
                                                  .units = ArmJointUnits()},
          physics_[j]);
      threads_[j] = std::jthread([e = emulators_[j].get()](std::stop_token st) { e->Run(st); });
    }
    for (int j = 0; j < 2; ++j) {
      drives_[j] =
          std::make_unique<hardware::epos2::Epos2Drive>(master_, ArmDriveConfig(j + 1, mode));
      drives_[j]->Configure();
      drives_[j]->StartOperational();
      drives_[j]->Enable();
    }
  }

  std::array<hardware::epos2::Epos2Drive*, 2> drives() {
    return {drives_[0].get(), drives_[1].get()};
  }
  hardware::epos2::Epos2Drive& drive(int j) { return *drives_[j]; }
  hardware::canopen::CanOpenMaster& master() { return master_; }

  /// One tick at 1 ms: drain the bus up to the deadline, update both drives (and `sensor`, if
  /// given), tick the diagram at k · 1 ms, send the SYNC. False (and `message`) if the tick failed.
  bool Tick(systems::EventExecutor& executor, long k, hardware::world::JointTorqueSensor* sensor,
            std::string* message = nullptr) {
    if (k == 0 || next_ == Clock::time_point{}) next_ = Clock::now();
    master_.RunUntil(next_);
    const Clock::time_point now = Clock::now();
    for (auto& d : drives_) d->Update(now);
    if (sensor != nullptr) sensor->Update(now);
    const systems::EventStatus s = executor.Tick(static_cast<double>(k) * 1e-3);
    if (!s.ok && message != nullptr) *message = s.message;
    master_.SendSync();
    next_ += std::chrono::milliseconds(1);
    return s.ok;
  }

 private:
  static emulation::devices::IdealJointPhysics::Params Physics(double q0) {
    return {.time_constant_s = 0.005,
            .inertia_kg_m2 = 0.01,
            .torque_per_amp_nm = 0.0259 * 50 * 0.8,
            .initial_position_rad = q0};
  }

  hardware::can::VirtualCanBus bus_;
  std::array<emulation::devices::IdealJointPhysics, 2> physics_;
  std::array<std::unique_ptr<hardware::can::CanTransport>, 2> node_ends_;
  std::unique_ptr<hardware::can::CanTransport> master_end_;
  hardware::canopen::CanOpenMaster master_;
  std::array<std::unique_ptr<emulation::devices::Epos2NodeEmulator>, 2> emulators_;
  std::array<std::jthread, 2> threads_;
  std::array<std::unique_ptr<hardware::epos2::Epos2Drive>, 2> drives_;
  Clock::time_point next_{};
};

/// The Net F/T box emulator on 127.0.0.1 (a free port) streaming `wrench` at 1 kHz, its client
/// streaming, and the rig's JointTorqueSensor on it.
class EmulatedHandSensor {
 public:
  explicit EmulatedHandSensor(const hardware::netft::NetFtWrench& wrench) : wrench_(wrench) {
    emulation::devices::NetFtBoxEmulator::Options bo;
    bo.port = 0;
    box_ = std::make_unique<emulation::devices::NetFtBoxEmulator>(
        bo, [w = wrench_](std::chrono::steady_clock::time_point) { return w; });
    box_thread_ = std::jthread([this] { box_->Run(); });
    hardware::netft::NetFtClient::Options co;
    co.host = "127.0.0.1";
    co.port = box_->port();
    client_ = std::make_unique<hardware::netft::NetFtClient>(co);
    hardware::world::SensorToJointMapping m;
    m.axis = hardware::world::SensorAxis::kZ;
    m.sign = 1.0;
    m.lever_arm_m = 0.0;
    sensor_ = std::make_unique<hardware::world::JointTorqueSensor>(*client_, m);
    client_->StartStreaming();
  }
  ~EmulatedHandSensor() {
    box_->RequestStop();
    box_thread_.join();
  }
  EmulatedHandSensor(const EmulatedHandSensor&) = delete;
  EmulatedHandSensor& operator=(const EmulatedHandSensor&) = delete;

  hardware::world::JointTorqueSensor& sensor() { return *sensor_; }
  emulation::devices::NetFtBoxEmulator& box() { return *box_; }
  const hardware::netft::NetFtWrench& wrench() const { return wrench_; }

 private:
  hardware::netft::NetFtWrench wrench_;
  std::unique_ptr<emulation::devices::NetFtBoxEmulator> box_;
  std::jthread box_thread_;
  std::unique_ptr<hardware::netft::NetFtClient> client_;
  std::unique_ptr<hardware::world::JointTorqueSensor> sensor_;
};

}  // namespace forcesync::test
