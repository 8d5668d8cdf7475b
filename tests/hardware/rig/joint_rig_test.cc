// The whole rig in-process: the EPOS2 node emulator on a VirtualCanBus (its own thread) around an
// ideal joint, the Net F/T box emulator on 127.0.0.1 (its own thread) streaming a wrench the test
// controls, and a small controller block in the loop. Each test is a real-time run of a second or
// two; limits not under test are generous so that a loaded machine does not trip them, and the
// limit under test is the one that must end the run — with the quick stop in the tick of detection.

#include "hardware/rig/joint_rig.h"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <mutex>
#include <thread>

#include "emulation/devices/epos2_node_emulator.h"
#include "emulation/devices/ideal_joint_physics.h"
#include "emulation/devices/netft_box_emulator.h"
#include "hardware/can/virtual_can_bus.h"
#include "hardware/epos2/epos2_error_codes.h"
#include "hardware/realtime/stop_request.h"
#include "systems/framework/feedback_loop.h"
#include "systems/framework/leaf_system.h"
#include "tests/support/counting_allocator.h"

namespace forcesync::hardware::rig {
namespace {

using Clock = std::chrono::steady_clock;
using safety::SafetyFaultCause;
using std::chrono::milliseconds;
constexpr double kT = 1e-3;
constexpr double kStart = 0.02;  // the controller's start angle [rad]

/// The controller for these tests: θ_d(t) = profile(t), a position command computed in its
/// update and held; NaN from tick `nan_tick` on if set.
class ProfileController final : public systems::LeafSystem {
 public:
  explicit ProfileController(std::function<double(double)> profile, long nan_tick = -1)
      : LeafSystem("controller"), profile_(std::move(profile)), nan_tick_(nan_tick) {
    DeclareInputPort<double>("angle");
    DeclareInputPort<double>("angular_velocity");
    DeclareInputPort<double>("external_torque");
    DeclareCache(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(kT, 0.0, &ProfileController::Update);
    DeclareOutputPort<double>(
        "drive_setpoint", [this](const systems::Context& c, double* y) { *y = cache(c)[0]; },
        systems::Feedthrough::None().TimeInvariant());
  }

 private:
  void Update(const systems::Context& c, std::span<double>) const {
    const long k = std::lround(c.time() / kT);
    mutable_cache(c)[0] = nan_tick_ >= 0 && k >= nan_tick_ ? std::nan("") : profile_(c.time());
  }
  std::function<double(double)> profile_;
  long nan_tick_;
};

/// Counts the control ticks (and, when asked, the allocations from tick 20 to the last).
class CountingObserver final : public RigTickObserver {
 public:
  void Begin(const systems::Context&, long expected) override { expected_ = expected; }
  void ControlLoopStarts() override {
    if (control_starts) control_starts();
  }
  void OnTick(const systems::Context& c) override {
    ++ticks;
    last_time = c.time();
    if (ticks == trigger_tick && trigger) trigger();
    if (!count_allocations) return;
    if (ticks == 20) {
      test::g_allocations.store(0);
      test::g_counting.store(true);
    }
    if (ticks == expected_) {
      test::g_counting.store(false);
      allocations = test::g_allocations.load();
    }
  }
  long ticks = 0;
  double last_time = -1;
  /// Called at the end of control tick `trigger_tick` − 1 (faults start in the control loop).
  long trigger_tick = -1;
  std::function<void()> trigger;
  /// Called right before control tick 0, after the approach and the tare.
  std::function<void()> control_starts;
  bool count_allocations = false;
  long allocations = -1;

 private:
  long expected_ = 0;
};

epos2::Epos2UnitConfig Units() {
  return {.encoder_lines_per_revolution = 500,
          .gear_ratio = 100,
          .invert_direction = false,
          .torque_constant_nm_per_a = 0.05,
          .gear_efficiency = 1.0};
}

class RigOnEmulators : public ::testing::Test {
 protected:
  explicit RigOnEmulators(bool with_log = true, double initial_angle = 0.0)
      : physics_({.time_constant_s = 0.004,
                  .inertia_kg_m2 = 0.01,
                  .torque_per_amp_nm = 5.0,
                  .initial_position_rad = initial_angle}),
        drive_end_(bus_.Connect("epos2")) {
    emulation::devices::Epos2NodeEmulator::Log log;
    if (with_log)
      log = [this](const emulation::devices::Epos2EmulatorEvent& e) {
        if (e.kind == "sync" || e.kind == "rpdo" || e.kind == "tpdo") return;
        std::lock_guard lock(mutex_);
        kinds_.emplace_back(e.kind);
      };
    emulator_ = std::make_unique<emulation::devices::Epos2NodeEmulator>(
        *drive_end_, emulation::devices::Epos2EmulatorConfig{.node_id = 1, .units = Units()},
        physics_, log);
    thread_ = std::jthread([this](std::stop_token st) { emulator_->Run(st); });
    emulation::devices::NetFtBoxEmulator::Options bo;
    bo.port = 0;
    box_ = std::make_unique<emulation::devices::NetFtBoxEmulator>(bo, [this](Clock::time_point) {
      return netft::NetFtWrench{{0.0, 0.0, force_z_.load()}, {0.0, 0.0, torque_z_.load()}};
    });
    box_thread_ = std::jthread([this] { box_->Run(); });
    Set("can.uri", "cannelloni:127.0.0.1:20000");  // a label: the transport is the virtual bus
    Set("epos2.encoder_lines", "500");
    Set("epos2.gear_ratio", "100");
    Set("epos2.torque_constant", "0.05");
    Set("epos2.gear_efficiency", "1");
    Set("epos2.continuous_current_limit", "2");
    Set("epos2.output_current_limit", "4");
    Set("epos2.max_following_error", "0.2");
    Set("epos2.max_velocity", "5");
    Set("epos2.quick_stop_deceleration", "50");
    Set("epos2.heartbeat_timeout", "0.5");
    Set("epos2.master_heartbeat_timeout", "0.5");
    Set("epos2.state_transition_timeout", "3");
    Set("can.sdo_timeout", "1");
    Set("netft.address", "127.0.0.1");
    Set("netft.port", std::to_string(box_->port()));
    Set("sensor_to_joint.sign", "1");
    Set("limits.angle_min", "-1");
    Set("limits.angle_max", "1");
    Set("limits.velocity", "3");
    Set("limits.braking_deceleration", "40");
    Set("limits.current", "4");
    Set("limits.contact_lever_arm", "0.05");  // 7 N m
    Set("limits.setpoint_rate", "2");
    Set("limits.sensor_age", "0.3");
    Set("limits.drive_feedback_age", "0.3");
    Set("limits.deadline_misses", "1000");
    Set("realtime.priority", "0");
    Set("realtime.lock_memory", "false");
    Set("tare.duration", "0.2");
    Set("tare.min_samples", "50");
    Set("start.approach_speed", "0.5");
    Set("stop.ramp", "0.1");
  }
  ~RigOnEmulators() override {
    box_->RequestStop();
    box_thread_.join();
  }

  void Set(const std::string& key, const std::string& value) { config_.SetValue(key, value); }
  /// The drive's firmware is never starved of the CPU; the emulator's thread on a loaded machine
  /// is, and then catches up a backlog of setpoints at once — a speed the real joint would not
  /// have. SCHED_FIFO (where allowed) keeps its physics honest for a test about where the joint
  /// stops. Only there: a real-time emulator competes with the rig's own (unprivileged) thread.
  void GiveTheDriveItsOwnClock() {
    sched_param sp{};
    sp.sched_priority = 1;
    (void)pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp);
  }
  /// Runs `action` from the control loop after `ticks` ticks (0.2 s by default).
  void AtTick(long ticks, std::function<void()> action) {
    observer_.trigger_tick = ticks;
    observer_.trigger = std::move(action);
  }
  void OpenRig() {
    config_.SetDriveMode(epos2::Epos2Mode::kPosition);
    rig_ = std::make_unique<JointRig>(config_);
    rig_->Open(bus_.Connect("master"));
  }
  RigRunReport RunFor(double duration, std::function<double(double)> profile, long nan_tick = -1,
                      realtime::StopRequest* stop = nullptr) {
    OpenRig();
    loop_ = systems::BuildFeedbackLoop(
        "loop", std::make_unique<ProfileController>(std::move(profile), nan_tick),
        rig_->BuildWorld());
    return rig_->Run(*loop_, kStart, duration, false, &observer_, stop);
  }
  static double Sine(double t) { return kStart + 0.05 * std::sin(2 * 3.14159265358979 * 0.5 * t); }

  /// The common reaction to every fault: latched with `cause`, quick stop in the tick of
  /// detection, during the control loop, the data logged so far kept, the drive stopped.
  void ExpectFault(const RigRunReport& r, SafetyFaultCause cause) {
    ASSERT_EQ(r.outcome, RigRunOutcome::kFault) << r.message;
    EXPECT_EQ(r.fault.cause, cause)
        << safety::SafetyFaultCauseName(r.fault.cause) << ": " << r.fault.message;
    EXPECT_TRUE(r.quick_stop_sent);
    EXPECT_EQ(r.quick_stop_tick, r.fault.tick);
    EXPECT_EQ(r.fault_phase, "control");
    EXPECT_EQ(r.phase, "control");  // the run ended where the fault was latched
    EXPECT_FALSE(r.stop.requested);
    ASSERT_GE(r.phases.size(), 2u);
    EXPECT_EQ(r.phases[r.phases.size() - 2].end, "fault");  // control, then the stop watched
    EXPECT_EQ(r.phases.back().name, "stop");
    EXPECT_EQ(observer_.ticks, r.fault.tick + 1);  // every tick up to the fault was seen
    EXPECT_NE(r.message.find(safety::SafetyFaultCauseName(cause)), std::string::npos);
    const emulation::devices::Epos2EmulatorSnapshot s = emulator_->Snapshot();
    EXPECT_NE(s.state, epos2::Cia402State::kOperationEnabled);
    EXPECT_NE(rig_->drive().last_controlword(), epos2::controlword::kEnableOperation);
  }
  bool Logged(const std::string& kind) {
    std::lock_guard lock(mutex_);
    return std::find(kinds_.begin(), kinds_.end(), kind) != kinds_.end();
  }

  can::VirtualCanBus bus_;
  emulation::devices::IdealJointPhysics physics_;
  std::unique_ptr<can::CanTransport> drive_end_;
  std::unique_ptr<emulation::devices::Epos2NodeEmulator> emulator_;
  std::jthread thread_;
  std::atomic<double> torque_z_{0.0}, force_z_{0.0};
  std::unique_ptr<emulation::devices::NetFtBoxEmulator> box_;
  std::jthread box_thread_;
  JointRigConfig config_;
  std::unique_ptr<JointRig> rig_;
  std::unique_ptr<systems::Diagram> loop_;
  CountingObserver observer_;
  std::mutex mutex_;
  std::vector<std::string> kinds_;
};

TEST_F(RigOnEmulators, PreflightApproachTareControlAndAControlledStop) {
  const RigRunReport r = RunFor(0.5, &Sine);
  ASSERT_EQ(r.outcome, RigRunOutcome::kCompleted) << r.message;
  std::vector<std::string> names;
  for (const PreflightItem& i : r.preflight.items) {
    EXPECT_TRUE(i.ok) << i.name << ": " << i.detail;
    names.push_back(i.name);
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"limits set", "drive found and configured",
                                      "drive operational", "drive not in fault", "sensor streaming",
                                      "joint inside its limits", "start angle reachable", "tare"}));
  EXPECT_EQ(r.control_ticks, 501);  // t = 0, 1 ms, …, 0.5 s
  EXPECT_EQ(observer_.ticks, 501);
  EXPECT_DOUBLE_EQ(observer_.last_time, 0.5);
  EXPECT_DOUBLE_EQ(r.controller_time_s, 0.5);
  EXPECT_EQ(r.latency.ticks, 501);
  EXPECT_EQ(r.wake_up_ns.size(), 501u);
  EXPECT_FALSE(r.quick_stop_sent);
  EXPECT_EQ(r.fault.cause, SafetyFaultCause::kNone);
  EXPECT_EQ(r.final_drive_state, "switch on disabled");
  EXPECT_GE(r.tare_samples, 50);
  bool approach = false, disabled = false;
  for (const RigEvent& e : r.events) {
    approach = approach || e.what.find("approach: 0.0000 -> 0.0200 rad") != std::string::npos;
    disabled = disabled || e.what == "drive disabled (switch on disabled)";
  }
  EXPECT_TRUE(approach);
  EXPECT_TRUE(disabled);
  // The joint followed the command: at the end of the ramp it holds near the last setpoint.
  EXPECT_NEAR(emulator_->Snapshot().measurement.position_rad, Sine(0.5), 0.01);
  // Every phase, in order, each done; the run ended in the last one.
  std::vector<std::string> phases;
  for (const RigPhaseRecord& p : r.phases) {
    phases.push_back(p.name);
    EXPECT_EQ(p.end, "done") << p.name;
    EXPECT_GE(p.duration_s, 0.0);
  }
  EXPECT_EQ(phases,
            (std::vector<std::string>{"real-time privileges", "limits", "boot wait",
                                      "SDO configuration", "PDO mapping", "operational",
                                      "fault check", "sensor streaming", "joint position", "enable",
                                      "approach", "tare", "control", "stop ramp", "stop"}));
  EXPECT_EQ(r.phase, "stop");
  EXPECT_FALSE(r.stop.requested);
  EXPECT_EQ(r.preflight.items.front().phase, "limits");
  EXPECT_EQ(r.preflight.items.back().phase, "tare");
}

TEST_F(RigOnEmulators, StalledSensorQuickStopsWithinTheConfiguredAge) {
  Set("limits.sensor_age", "0.02");
  AtTick(200, [this] {
    emulation::devices::NetFtBoxEmulator::Faults f;
    f.stall = true;
    box_->SetFaults(f);
  });
  const RigRunReport r = RunFor(5.0, &Sine);
  ExpectFault(r, SafetyFaultCause::kSensorStale);
  // Detected at the first tick whose newest record is older than the limit.
  EXPECT_GT(r.fault.value, 0.02);
  EXPECT_LT(r.fault.value, 0.02 + 0.05);  // one tick late plus a generous scheduling allowance
}

TEST_F(RigOnEmulators, SaturatedSensor) {
  AtTick(200, [this] {
    emulation::devices::NetFtBoxEmulator::Faults f;
    f.saturate = true;
    box_->SetFaults(f);
  });
  ExpectFault(RunFor(5.0, &Sine), SafetyFaultCause::kSensorSaturated);
}

TEST_F(RigOnEmulators, TorqueOverTheLimit) {
  AtTick(200, [this] { torque_z_.store(7.5); });  // limit 140 N × 0.05 m = 7 N m
  const RigRunReport r = RunFor(5.0, &Sine);
  ExpectFault(r, SafetyFaultCause::kExternalTorque);
  EXPECT_DOUBLE_EQ(r.fault.limit, 7.0);
}

TEST_F(RigOnEmulators, JointLimitWithItsBrakingDistance) {
  Set("limits.angle_max", "0.3");
  // The command moves at 1 rad/s towards 0.3 rad. The supervisor assumes braking at 20 rad/s²,
  // below the drive's quick stop deceleration of 50 rad/s², as an integrator would: the emulated
  // joint (a 4 ms lag behind the setpoint) can be faster than the command at the quick stop when
  // its thread, starved on a loaded machine, catches up a backlog of setpoints (speed = lag / τ).
  // The stopping point d = v T + v²/(2·20) = 0.026 rad ahead of the command trips first; from
  // there the drive stops within v²/(2·50) of the last setpoint it accepted, inside the limit
  // for any speed at the quick stop below √(2·50·0.026) ≈ 1.6 rad/s. The velocity and current
  // limits (not under test) are opened for those catch-up spikes.
  GiveTheDriveItsOwnClock();
  Set("limits.braking_deceleration", "20");
  Set("limits.velocity", "10");
  Set("limits.current", "40");
  const RigRunReport r = RunFor(5.0, [](double t) { return kStart + 1.0 * t; });
  ExpectFault(r, SafetyFaultCause::kJointLimit);
  std::string events;
  for (const RigEvent& e : r.events) events += std::to_string(e.time_s) + " " + e.what + "\n";
  EXPECT_LT(emulator_->Snapshot().measurement.position_rad, 0.3)
      << r.fault.message << " (value " << r.fault.value << ", tick " << r.fault.tick << ")\n"
      << events;
}

TEST_F(RigOnEmulators, NanFromTheController) {
  const RigRunReport r = RunFor(5.0, &Sine, 300);
  ExpectFault(r, SafetyFaultCause::kNonFinite);
  EXPECT_EQ(r.fault.tick, 300);
  EXPECT_NE(std::string(r.fault.message).find("controller"), std::string::npos) << r.fault.message;
}

TEST_F(RigOnEmulators, EmcyFromTheDrive) {
  AtTick(200, [this] { emulator_->InjectFault(epos2::epos2_error::kOverCurrent, Clock::now()); });
  const RigRunReport r = RunFor(5.0, &Sine);
  ExpectFault(r, SafetyFaultCause::kDriveEmcy);
  EXPECT_EQ(r.fault.value, 0x2310);
  EXPECT_NE(std::string(r.fault.message).find("Over Current Error"), std::string::npos);
}

TEST_F(RigOnEmulators, DriveHeartbeatLost) {
  // The fixture's 0.5 s heartbeat timeout, not less: the emulator's (unprivileged) thread on a
  // loaded machine can miss a shorter one during the approach, before the heartbeat is stopped.
  AtTick(200, [this] { emulator_->StopHeartbeat(Clock::now()); });
  ExpectFault(RunFor(5.0, &Sine), SafetyFaultCause::kDriveHeartbeatLost);
}

TEST_F(RigOnEmulators, ConsecutiveDeadlineMissesWhenTheDrivesAnswerComesLate) {
  // Paced by the drive's SYNC answer, waiting at most 0.5 ms past each deadline. A master cannot
  // tell which SYNC a TPDO answers (the EPOS2's SYNC has no counter): a drive steadily 10 ms late
  // looks like one on time, 10 ms behind. What it sees is the onset: from the first SYNC after
  // the drive becomes 10 ms (ten periods) late, no answer at all for 10 ms. The onset is right
  // before control tick 0, so ticks 0, 1, 2 each miss their deadline — by the drive's verdict, or
  // by starting late (a loaded machine can only add misses, never take one away) — and the third
  // in a row ends the run: at tick 2, or earlier when the loop itself was late too, or at tick 3
  // if one answer to the tare's last SYNC comes in tick 0's wait. The approach and the tare before
  // do not hold their misses against the limit (docs/running_on_the_robot.md), so nothing before
  // the control loop can end the run this way. The tare's checks and the ages are not under
  // test: a loaded machine's stalls (ticks run back to back see few distinct records, the emulated
  // joint catches up a backlog, either thread stalled for half a second) are allowed for.
  Set("realtime.pacing", "sync");
  Set("realtime.sync_timeout", "0.0005");
  Set("limits.deadline_misses", "3");
  Set("tare.min_samples", "1");
  Set("tare.max_velocity", "0.5");
  Set("limits.sensor_age", "1");
  Set("limits.drive_feedback_age", "1");
  Set("epos2.heartbeat_timeout", "2");
  Set("epos2.master_heartbeat_timeout", "2");
  observer_.control_starts = [this] {
    emulator_->SetResponseLatency(std::chrono::milliseconds(10));
  };
  const RigRunReport r = RunFor(5.0, &Sine);
  ExpectFault(r, SafetyFaultCause::kDeadlineMisses);
  EXPECT_LE(r.fault.tick, 3);
  EXPECT_GE(r.fault.value, 3.0);  // the misses in a row counted at detection
  EXPECT_EQ(r.fault.limit, 3.0);
  EXPECT_NE(std::string(r.fault.message).find("consecutive deadlines missed (limit 3)"),
            std::string::npos)
      << r.fault.message;
  // What the master saw: every control tick up to the fault that started on time waited for an
  // answer that did not come (but for one that may have seen the tare's leftover).
  ASSERT_EQ(r.wake_up_ns.size(), static_cast<std::size_t>(r.fault.tick + 1));
  std::uint64_t on_time = 0;
  for (const auto w : r.wake_up_ns) on_time += w < 1'000'000 ? 1 : 0;
  EXPECT_GE(r.sync_timeouts + 1, on_time) << on_time << " control ticks started on time";
  // The data so far kept: the record names the fault.
  bool latched = false;
  for (const RigEvent& e : r.events)
    latched = latched || e.what.find("fault latched: deadline-misses") != std::string::npos;
  EXPECT_TRUE(latched);
}

TEST_F(RigOnEmulators, TenPercentRdtLossRunsOnAndIsCounted) {
  AtTick(1, [this] {
    emulation::devices::NetFtBoxEmulator::Faults f;
    f.drop_fraction = 0.1;
    box_->SetFaults(f);
  });
  const RigRunReport r = RunFor(1.0, &Sine);
  ASSERT_EQ(r.outcome, RigRunOutcome::kCompleted) << r.message;
  const double lost = static_cast<double>(r.sensor.records_lost);
  const double all = lost + static_cast<double>(r.sensor.records_received);
  EXPECT_GT(lost, 0.05 * all);
  EXPECT_LT(lost, 0.15 * all);
}

TEST_F(RigOnEmulators, AnSdoAbortDuringStartUpFailsThePreflightAndEnablesNothing) {
  Set("epos2.continuous_current_limit", "12");  // the EPOS2 70/10 allows 10 A
  Set("epos2.output_current_limit", "20");
  const RigRunReport r = RunFor(1.0, &Sine);
  ASSERT_EQ(r.outcome, RigRunOutcome::kPreflightFailed);
  EXPECT_NE(r.message.find("drive found and configured"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("0x6410:01"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("0x0609003"), std::string::npos) << r.message;
  EXPECT_FALSE(r.quick_stop_sent);
  EXPECT_EQ(observer_.ticks, 0);
  EXPECT_NE(emulator_->Snapshot().state, epos2::Cia402State::kOperationEnabled);
}

TEST_F(RigOnEmulators, CtrlCIsAControlledStop) {
  realtime::StopRequest stop;
  AtTick(500, [&stop] { stop.Request(); });
  const RigRunReport r = RunFor(10.0, &Sine, -1, &stop);
  ASSERT_EQ(r.outcome, RigRunOutcome::kOperatorStop) << r.message;
  EXPECT_EQ(r.stop.phase, "control");
  EXPECT_EQ(r.phase, "control");
  EXPECT_NE(r.stop.action.find("controlled stop"), std::string::npos) << r.stop.action;
  EXPECT_FALSE(r.quick_stop_sent);
  EXPECT_EQ(r.final_drive_state, "switch on disabled");
  EXPECT_LT(r.controller_time_s, 10.0);
  bool ramped = false;
  for (const RigEvent& e : r.events) ramped = ramped || e.what.find("ramped") != std::string::npos;
  EXPECT_TRUE(ramped);
  EXPECT_FALSE(Logged("fault"));
}

// A stop request before the drive is enabled ends the run in the phase it came: here the boot
// wait of a node nothing answers as (the emulated drive is node 1), whose 10 s timeout it does
// not wait out. Nothing was enabled, so nothing is stopped; no fault is made up.
TEST_F(RigOnEmulators, AStopRequestInTheBootWaitEndsTheRunThere) {
  Set("epos2.node_id", "2");
  Set("epos2.boot_timeout", "10");
  Set("can.sdo_timeout", "0.05");
  realtime::StopRequest stop;
  Clock::time_point requested{};
  std::jthread operator_([&] {
    std::this_thread::sleep_for(milliseconds(300));
    requested = Clock::now();
    stop.Request();
  });
  const RigRunReport r = RunFor(5.0, &Sine, -1, &stop);
  const Clock::time_point returned = Clock::now();
  operator_.join();
  const auto after = returned - requested;
  ASSERT_EQ(r.outcome, RigRunOutcome::kOperatorStop) << r.message;
  EXPECT_EQ(r.phase, "boot wait");
  EXPECT_EQ(r.stop.phase, "boot wait");
  EXPECT_NE(r.stop.action.find("nothing was enabled"), std::string::npos) << r.stop.action;
  EXPECT_NE(r.message.find("in phase \"boot wait\""), std::string::npos) << r.message;
  // Generous for a loaded machine; the rig looks at the request at least every 10 ms.
  EXPECT_LT(after, milliseconds(2000));
  EXPECT_EQ(r.fault.cause, SafetyFaultCause::kNone);
  EXPECT_FALSE(r.quick_stop_sent);
  EXPECT_EQ(observer_.ticks, 0);
  ASSERT_FALSE(r.phases.empty());
  EXPECT_EQ(r.phases.back().name, "boot wait");
  EXPECT_EQ(r.phases.back().end, "stopped");
}

// The pre-flight on its own (a dry run) stops in the phase the request came: the configuration,
// each SDO answer 20 ms late.
TEST_F(RigOnEmulators, AStopRequestEndsThePreflightInItsPhase) {
  emulator_->SetResponseLatency(milliseconds(20));
  OpenRig();
  realtime::StopRequest stop;
  std::jthread operator_([&] {
    const auto until = Clock::now() + std::chrono::seconds(10);
    while (!Logged("sdo-download") && Clock::now() < until)
      std::this_thread::sleep_for(milliseconds(2));
    stop.Request();
  });
  const PreflightReport p = rig_->Preflight(kStart, false, &stop);
  EXPECT_FALSE(p.ok());
  EXPECT_TRUE(p.stop.requested);
  EXPECT_EQ(p.stop.phase, "SDO configuration");
  EXPECT_EQ(p.phase, "SDO configuration");
  EXPECT_EQ(p.FirstFailure(), "stopped by the operator in phase \"SDO configuration\"");
  EXPECT_NE(emulator_->Snapshot().state, epos2::Cia402State::kOperationEnabled);
}

// A stop request in the control loop is a controlled stop; a further one during its stop ramp
// (made 5 s long) cuts the ramp short with the drive's quick stop — the operator's, not a fault.
TEST_F(RigOnEmulators, AFurtherStopRequestCutsTheStopRampShortWithAQuickStop) {
  Set("stop.ramp", "5");
  realtime::StopRequest stop;
  std::atomic<bool> first{false};
  AtTick(200, [&] {
    stop.Request();
    first = true;
  });
  std::jthread operator_([&] {
    const auto until = Clock::now() + std::chrono::seconds(20);
    while (!first && Clock::now() < until) std::this_thread::sleep_for(milliseconds(2));
    std::this_thread::sleep_for(milliseconds(500));  // into the ramp
    stop.Request();
  });
  const RigRunReport r = RunFor(10.0, &Sine, -1, &stop);
  ASSERT_EQ(r.outcome, RigRunOutcome::kOperatorStop) << r.message;
  EXPECT_EQ(r.stop.phase, "control");
  EXPECT_NE(r.stop.action.find("a further request in phase \"stop ramp\""), std::string::npos)
      << r.stop.action;
  EXPECT_TRUE(r.quick_stop_sent);
  EXPECT_EQ(r.fault.cause, SafetyFaultCause::kNone);
  std::vector<std::string> ends;
  for (const RigPhaseRecord& p : r.phases) ends.push_back(p.name + ":" + p.end);
  ASSERT_GE(ends.size(), 3u);
  EXPECT_EQ(std::vector<std::string>(ends.end() - 3, ends.end()),
            (std::vector<std::string>{"control:stopped", "stop ramp:stopped", "stop:done"}));
  EXPECT_EQ(r.final_drive_state, "switch on disabled");
  EXPECT_FALSE(Logged("fault"));
}

TEST_F(RigOnEmulators, ADriveInFaultIsResetOnlyWhenAsked) {
  OpenRig();
  rig_->drive().Configure();
  rig_->drive().StartOperational();
  emulator_->InjectFault(epos2::epos2_error::kFollowingError, Clock::now());
  rig_->master().RunUntil(Clock::now() + milliseconds(200));
  PreflightReport p = rig_->Preflight(kStart, false);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.FirstFailure().find("the drive is in fault (last error 0x8611 Following Error)"),
            std::string::npos)
      << p.FirstFailure();
  EXPECT_NE(p.FirstFailure().find("--reset-fault"), std::string::npos);
  p = rig_->Preflight(kStart, true);
  EXPECT_TRUE(p.ok()) << p.FirstFailure();
  EXPECT_TRUE(Logged("fault-reset"));
  // The item says what was, and what was done (the last error is unknown now: the first
  // pre-flight's NMT reset cleared the history, and 0x0000 is not reported as the drive's error).
  bool said = false;
  for (const PreflightItem& i : p.items)
    said = said || (i.name == "drive not in fault" &&
                    i.detail.find("the drive was in fault (last error unknown)") == 0 &&
                    i.detail.find("reset as asked (--reset-fault)") != std::string::npos);
  std::string items;
  for (const PreflightItem& i : p.items) items += i.name + ": " + i.detail + "\n";
  EXPECT_TRUE(said) << items;
}

TEST_F(RigOnEmulators, ATareWithALoadOnTheSensorStopsTheStart) {
  force_z_.store(12.0);  // tare.max_force is 5 N
  const RigRunReport r = RunFor(1.0, &Sine);
  ASSERT_EQ(r.outcome, RigRunOutcome::kPreflightFailed);
  EXPECT_NE(r.message.find("tare: the force/torque sensor's offset at rest is 12.000 N"),
            std::string::npos)
      << r.message;
  EXPECT_EQ(observer_.ticks, 0);  // the controller never ran
  EXPECT_FALSE(r.quick_stop_sent);
}

class RigOutsideItsLimits : public RigOnEmulators {
 protected:
  RigOutsideItsLimits() : RigOnEmulators(true, 1.2) {}
};

TEST_F(RigOutsideItsLimits, ThePreflightRefusesAJointOutsideItsLimits) {
  const RigRunReport r = RunFor(1.0, &Sine);
  ASSERT_EQ(r.outcome, RigRunOutcome::kPreflightFailed);
  EXPECT_NE(r.message.find("joint inside its limits: the joint is at 1.2000 rad, outside"),
            std::string::npos)
      << r.message;
  EXPECT_FALSE(Logged("402-state") &&
               emulator_->Snapshot().state == epos2::Cia402State::kOperationEnabled);
}

class QuietRig : public RigOnEmulators {
 protected:
  QuietRig() : RigOnEmulators(false) {}
};

TEST_F(QuietRig, TheControlLoopAllocatesNothingPerTick) {
  observer_.count_allocations = true;
  const RigRunReport r = RunFor(1.0, &Sine);
  ASSERT_EQ(r.outcome, RigRunOutcome::kCompleted) << r.message;
  // Every tick from the 20th to the last: bus, drive, sensor, the loop diagram, the supervisor,
  // the command, the SYNC — and the emulators' threads alike.
  EXPECT_EQ(observer_.allocations, 0);
}

}  // namespace
}  // namespace forcesync::hardware::rig
