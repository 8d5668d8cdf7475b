// The hardware world's blocks against the EPOS2 node emulator (on a VirtualCanBus, in a thread of
// its own) and the Net F/T box emulator (UDP on 127.0.0.1): the joint block latches the drive's
// newest feedback in its update, which runs first in the tick although its input comes from the
// controller, and its publish sends the command the controller computed in the SAME tick from
// that measurement; the gate can replace it by a quick stop; the sensor block maps the wrench to
// the joint axis and subtracts the tare.

#include "hardware/world/hardware_joint_world.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "emulation/devices/epos2_node_emulator.h"
#include "emulation/devices/ideal_joint_physics.h"
#include "emulation/devices/netft_box_emulator.h"
#include "hardware/can/virtual_can_bus.h"
#include "hardware/canopen/canopen_master.h"
#include "hardware/epos2/epos2_drive.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/event_executor.h"
#include "systems/framework/feedback_loop.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::hardware::world {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
constexpr double kT = 1e-3;

epos2::Epos2UnitConfig Units() {
  return {.encoder_lines_per_revolution = 500,
          .gear_ratio = 100,
          .invert_direction = false,
          .torque_constant_nm_per_a = 0.05,
          .gear_efficiency = 1.0};
}

/// A gate that records what it was asked and answers as told.
class RecordingGate final : public CommandGate {
 public:
  CommandDecision Review(double t, std::span<const double> setpoint) override {
    times.push_back(t);
    setpoints.push_back(setpoint[0]);
    if (quick_stop_from >= 0 && t >= quick_stop_from) return {CommandDecision::Action::kQuickStop};
    return {CommandDecision::Action::kSend};
  }
  void Sent(const CommandDecision&, std::span<const double>, bool a) override {
    accepted.push_back(a);
  }
  std::vector<double> times, setpoints;
  std::vector<bool> accepted;
  double quick_stop_from = -1;
};

/// A controller for the test: θ_d = θ_k + 0.001 computed in its update from the angle of THIS
/// tick, held in the cache (its output reads no input: no algebraic loop with the world).
class NudgeController final : public systems::LeafSystem {
 public:
  NudgeController() : LeafSystem("controller") {
    angle_ = DeclareInputPort<double>("angle");
    DeclareInputPort<double>("angular_velocity");
    DeclareInputPort<double>("external_torque");
    DeclareCache(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(kT, 0.0, &NudgeController::Update);
    DeclareOutputPort<double>(
        "drive_setpoint", [this](const systems::Context& c, double* y) { *y = cache(c)[0]; },
        systems::Feedthrough::None().TimeInvariant());
  }

 private:
  void Update(const systems::Context& c, std::span<double>) const {
    mutable_cache(c)[0] = EvalInput(c, angle_) + 0.001;
  }
  systems::InputPort<double> angle_;
};

class WorldOnEmulators : public ::testing::Test {
 protected:
  WorldOnEmulators()
      : physics_({.time_constant_s = 0.005,
                  .inertia_kg_m2 = 0.01,
                  .torque_per_amp_nm = 5.0,
                  .initial_position_rad = 0.05}),
        drive_end_(bus_.Connect("epos2")),
        master_end_(bus_.Connect("master")),
        master_(*master_end_, {.node_id = 0x7F,
                               .heartbeat_period = milliseconds(10),
                               .sdo_timeout = milliseconds(1000)}) {
    emulator_ = std::make_unique<emulation::devices::Epos2NodeEmulator>(
        *drive_end_, emulation::devices::Epos2EmulatorConfig{.node_id = 1, .units = Units()},
        physics_, [this](const emulation::devices::Epos2EmulatorEvent& e) {
          if (e.kind == "402-state") {
            std::lock_guard lock(mutex_);
            states_.push_back(e.value);
          }
        });
    thread_ = std::jthread([this](std::stop_token st) { emulator_->Run(st); });
    epos2::Epos2Config c;
    c.node_id = 1;
    c.mode = epos2::Epos2Mode::kPosition;
    c.units = Units();
    c.continuous_current_limit_a = 2.0;
    c.output_current_limit_a = 4.0;
    c.max_following_error_rad = 0.2;
    c.max_velocity_rad_s = 5.0;
    c.drive_heartbeat_timeout = milliseconds(500);
    c.master_heartbeat_timeout = milliseconds(500);
    c.state_transition_timeout = milliseconds(3000);
    drive_ = std::make_unique<epos2::Epos2Drive>(master_, c);
    drive_->Configure();
    drive_->StartOperational();
    drive_->Enable();
    emulation::devices::NetFtBoxEmulator::Options bo;
    bo.port = 0;
    box_ = std::make_unique<emulation::devices::NetFtBoxEmulator>(bo, [](Clock::time_point) {
      // 0.25 N m about z, 2 N along y: with the sensor 5 cm off the axis along x, the moment
      // about the joint is 0.25 + 0.05 · 2 = 0.35 N m (sensor_to_joint_mapping_test.cc).
      return netft::NetFtWrench{{0.0, 2.0, 1.0}, {0.0, 0.0, 0.25}};
    });
    box_thread_ = std::jthread([this] { box_->Run(); });
    netft::NetFtClient::Options co;
    co.host = "127.0.0.1";
    co.port = box_->port();
    client_ = std::make_unique<netft::NetFtClient>(co);
    sensor_ = std::make_unique<JointTorqueSensor>(
        *client_, SensorToJointMapping{SensorAxis::kZ, -1.0, 0.05, SensorAxis::kX});
    client_->StartStreaming();
  }
  ~WorldOnEmulators() override {
    box_->RequestStop();
    box_thread_.join();
  }

  /// n ticks: drain the bus, update the drive and the sensor, tick the diagram, send the SYNC.
  void Ticks(systems::EventExecutor& executor, long first, long n) {
    Clock::time_point next = Clock::now();
    for (long k = first; k < first + n; ++k) {
      master_.RunUntil(next);
      const Clock::time_point now = Clock::now();
      drive_->Update(now);
      sensor_->Update(now);
      const systems::EventStatus s = executor.Tick(static_cast<double>(k) * kT);
      ASSERT_TRUE(s.ok) << s.message;
      master_.SendSync();
      next += milliseconds(1);
    }
  }

  can::VirtualCanBus bus_;
  emulation::devices::IdealJointPhysics physics_;
  std::unique_ptr<can::CanTransport> drive_end_, master_end_;
  canopen::CanOpenMaster master_;
  std::unique_ptr<emulation::devices::Epos2NodeEmulator> emulator_;
  std::jthread thread_;
  std::unique_ptr<epos2::Epos2Drive> drive_;
  std::unique_ptr<emulation::devices::NetFtBoxEmulator> box_;
  std::jthread box_thread_;
  std::unique_ptr<netft::NetFtClient> client_;
  std::unique_ptr<JointTorqueSensor> sensor_;
  std::mutex mutex_;
  std::vector<std::int64_t> states_;
};

TEST_F(WorldOnEmulators, ThePublishSendsTheCommandComputedInTheSameTickFromItsMeasurement) {
  RecordingGate gate;
  auto loop = systems::BuildFeedbackLoop("loop", std::make_unique<NudgeController>(),
                                         BuildHardwareJointWorld(*drive_, *sensor_, gate, kT));
  auto context = loop->CreateDefaultContext();
  systems::EventExecutor executor(context.get());
  const auto& world = static_cast<const systems::Diagram&>(loop->GetSubsystemByName("world"));
  const auto angle = world.GetOutputPort<double>("angle");
  std::vector<double> latched;
  Clock::time_point next = Clock::now();
  for (long k = 0; k < 300; ++k) {
    master_.RunUntil(next);
    const Clock::time_point now = Clock::now();
    drive_->Update(now);
    sensor_->Update(now);
    const double measured = drive_->feedback().position_rad;
    ASSERT_TRUE(executor.Tick(static_cast<double>(k) * kT).ok);
    latched.push_back(context->GetOutput(angle));
    EXPECT_EQ(latched.back(), measured);  // the update latched the newest feedback
    master_.SendSync();
    next += milliseconds(1);
  }
  ASSERT_EQ(gate.setpoints.size(), 300u);
  for (size_t k = 0; k < 300; ++k) {
    EXPECT_DOUBLE_EQ(gate.times[k], static_cast<double>(k) * kT);
    // The command of tick k is θ_k + 0.001: the controller's update of this tick, after the
    // joint's (whose input it feeds), before this tick's publish.
    EXPECT_DOUBLE_EQ(gate.setpoints[k], latched[k] + 0.001) << "tick " << k;
    EXPECT_TRUE(gate.accepted[k]);
  }
  // The joint follows the nudges upward; the emulator applied them.
  EXPECT_GT(drive_->feedback().position_rad, 0.05 + 0.01);
  EXPECT_EQ(context->GetOutput(world.GetOutputPort<double>("drive_state")),
            static_cast<double>(epos2::Cia402State::kOperationEnabled));
}

TEST_F(WorldOnEmulators, AQuickStopDecisionReplacesTheCommand) {
  RecordingGate gate;
  gate.quick_stop_from = 0.050;
  auto loop = systems::BuildFeedbackLoop("loop", std::make_unique<NudgeController>(),
                                         BuildHardwareJointWorld(*drive_, *sensor_, gate, kT));
  auto context = loop->CreateDefaultContext();
  systems::EventExecutor executor(context.get());
  Ticks(executor, 0, 200);
  EXPECT_EQ(drive_->last_controlword(), epos2::controlword::kQuickStop);
  const epos2::Cia402State s = drive_->state();
  EXPECT_TRUE(s == epos2::Cia402State::kQuickStopActive ||
              s == epos2::Cia402State::kSwitchOnDisabled)
      << epos2::Cia402StateName(s);
  std::lock_guard lock(mutex_);
  bool quick_stop_seen = false;
  for (std::int64_t v : states_)
    quick_stop_seen =
        quick_stop_seen || v == static_cast<int>(epos2::Cia402State::kQuickStopActive);
  EXPECT_TRUE(quick_stop_seen);
}

TEST_F(WorldOnEmulators, TheSensorBlockGivesTheTaredTorqueAboutTheJointAxisWithItsAgeAndStatus) {
  RecordingGate gate;
  auto world = BuildHardwareJointWorld(*drive_, *sensor_, gate, kT);
  auto context = world->CreateDefaultContext();
  context->FixInputPort(world->GetInputPort<double>("drive_setpoint"), 0.05);
  systems::EventExecutor executor(context.get());
  sensor_->SetBias({{0.0, 0.0, 0.0}, {0.0, 0.0, 0.05}});
  Ticks(executor, 0, 100);
  ASSERT_TRUE(sensor_->reading().has_sample);
  const double tau = context->GetOutput(world->GetOutputPort<double>("external_torque"));
  // sign −1 · (T_z − bias + d F_y) = −(0.25 − 0.05 + 0.05 · 2) = −0.3 N m (counts round at 1e-6).
  EXPECT_NEAR(tau, -0.3, 2e-6);
  EXPECT_NEAR(context->GetOutput(world->GetOutputPort<double>("contact_force")), std::sqrt(5.0),
              2e-6);
  EXPECT_EQ(context->GetOutput(world->GetOutputPort<double>("sensor_status")), 0.0);
  const double age = context->GetOutput(world->GetOutputPort<double>("sensor_age"));
  EXPECT_GE(age, 0.0);
  EXPECT_LT(age, 1.0);  // streaming at 1 kHz: young (bound generous for a loaded machine)

  emulation::devices::NetFtBoxEmulator::Faults f;
  f.saturate = true;
  box_->SetFaults(f);
  Ticks(executor, 100, 100);
  EXPECT_EQ(context->GetOutput(world->GetOutputPort<double>("sensor_status")),
            static_cast<double>(0x80020000u));
}

}  // namespace
}  // namespace forcesync::hardware::world
