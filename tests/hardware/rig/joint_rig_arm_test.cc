// The arm's rig in-process: JointRig with ArmMechanics (made by ArmRigConfig from the values of
// examples/rigs/emulated_arm.yaml) on two EPOS2 node emulators (nodes 1 and 2, an ideal joint
// each, their own threads) on one VirtualCanBus, the Net F/T box emulator on 127.0.0.1 (its own
// thread), and a small controller with the arm world's ports (joint_state in, joint_torque out:
// current mode) that commands a constant current of its own to each joint. The pre-flight reads
// and checks each node; one SYNC per tick serves both; a breach of either joint quick-stops both;
// the control loop allocates nothing per tick.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "emulation/devices/drive_physics.h"
#include "emulation/devices/epos2_node_emulator.h"
#include "emulation/devices/ideal_joint_physics.h"
#include "emulation/devices/netft_box_emulator.h"
#include "hardware/can/virtual_can_bus.h"
#include "hardware/rig/arm_rig_config.h"
#include "hardware/rig/joint_rig.h"
#include "systems/framework/feedback_loop.h"
#include "systems/framework/leaf_system.h"
#include "tests/support/counting_allocator.h"
#include "tests/support/emulated_arm.h"

namespace forcesync::hardware::rig {
namespace {

using Clock = std::chrono::steady_clock;
using safety::SafetyFaultCause;
using std::chrono::milliseconds;
constexpr double kT = 1e-3;
// The paper's start pose (the hand at (0.2, 0) m with l1 = l2 = 0.2 m); the emulated joints
// start there, so that current mode (which does not move them) may start.
constexpr double kQ1 = -std::numbers::pi / 3.0;
constexpr double kQ2 = 2.0 * std::numbers::pi / 3.0;
// η N k_t of each joint (tests/support/emulated_arm.h's units): 0.8 · 50 · 0.0259 N m/A.
constexpr double kNmPerA = 0.8 * 50 * 0.0259;
// Each joint's own current [A], distinct in size and sign (whole mA: the RPDO's unit).
constexpr double kCurrent1 = 0.010;
constexpr double kCurrent2 = -0.015;

/// The controller for these tests, with the arm world's ports: joint_state Vector4d in, joint
/// torque Vector2d out (current mode). Its update reads the joint state (NaN in it makes its
/// command NaN) and commands τ_j = η N k_t · i_j, held.
class ConstantCurrentController final : public systems::LeafSystem {
 public:
  ConstantCurrentController(double i1, double i2) : LeafSystem("controller"), i1_(i1), i2_(i2) {
    state_ = DeclareInputPort<Eigen::Vector4d>("joint_state");
    DeclareCache(Eigen::VectorXd::Zero(2));
    DeclarePeriodicDiscreteUpdate(kT, 0.0, &ConstantCurrentController::Update);
    DeclareOutputPort<Eigen::Vector2d>(
        "joint_torque",
        [this](const systems::Context& c, Eigen::Vector2d* y) {
          const auto v = cache(c);
          *y << v[0], v[1];
        },
        systems::Feedthrough::None().TimeInvariant());
  }

 private:
  void Update(const systems::Context& c, std::span<double>) const {
    const Eigen::Vector4d& x = EvalInput(c, state_);
    const double finite = x.allFinite() ? 1.0 : std::nan("");
    mutable_cache(c)[0] = kNmPerA * i1_ * finite;
    mutable_cache(c)[1] = kNmPerA * i2_ * finite;
  }
  systems::InputPort<Eigen::Vector4d> state_;
  double i1_, i2_;
};

/// An ideal joint (IdealJointPhysics) that remembers, for the test, the current demands its
/// emulated drive's power stage made: how many, and how many at `target` (±0.5 mA). Atomics only:
/// it allocates nothing.
class RecordingJoint final : public emulation::devices::DrivePhysics {
 public:
  explicit RecordingJoint(double q0)
      : joint_({.time_constant_s = 0.005,
                .inertia_kg_m2 = 0.01,
                .torque_per_amp_nm = kNmPerA,
                .initial_position_rad = q0}) {}
  void Step(const emulation::devices::DriveDemand& d, double dt_s) override {
    if (d.kind == emulation::devices::DriveDemand::Kind::kCurrent) {
      ++current_demands;
      if (std::abs(d.value - target.load()) < 5e-4) ++at_target;
      if (std::abs(d.value - other.load()) < 5e-4) ++at_other;
    }
    joint_.Step(d, dt_s);
  }
  emulation::devices::DriveMeasurement Measure() const override { return joint_.Measure(); }

  std::atomic<double> target{1e9}, other{1e9};  ///< its own current, the other joint's [A]
  std::atomic<long> current_demands{0}, at_target{0}, at_other{0};

 private:
  emulation::devices::IdealJointPhysics joint_;
};

/// A third endpoint on the bus that counts what it sees: every frame, and the SYNCs (COB-ID
/// 0x080, whoever sends them).
class BusSpy {
 public:
  explicit BusSpy(can::VirtualCanBus& bus)
      : end_(bus.Connect("spy", {.receive_queue_capacity = 65536, .faults = {}})),
        thread_([this](std::stop_token st) {
          can::CanFrame f;
          while (!st.stop_requested())
            if (end_->Receive(&f, std::chrono::microseconds(5000))) {
              ++frames;
              if (f.id == 0x080 && !f.extended) ++syncs;
            }
        }) {}
  std::atomic<long> frames{0}, syncs{0};

 private:
  std::unique_ptr<can::CanTransport> end_;
  std::jthread thread_;
};

/// Counts the control ticks (and, when asked, the allocations from tick 20 to the last), and
/// reads the master's SYNC count at the control loop's start and its last tick.
class ArmObserver final : public RigTickObserver {
 public:
  void Begin(const systems::Context&, long expected) override { expected_ = expected; }
  void ControlLoopStarts() override {
    if (syncs_sent) syncs_at_start = syncs_sent();
  }
  void OnTick(const systems::Context& c) override {
    ++ticks;
    last_time = c.time();
    if (ticks == expected_ && syncs_sent) syncs_at_last_tick = syncs_sent();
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
  bool count_allocations = false;
  long allocations = -1;
  std::function<std::uint64_t()> syncs_sent;  ///< the rig's master's syncs_sent()
  std::uint64_t syncs_at_start = 0, syncs_at_last_tick = 0;

 private:
  long expected_ = 0;
};

class ArmRigOnEmulators : public ::testing::Test {
 protected:
  explicit ArmRigOnEmulators(bool with_spy = true)
      : joints_{std::make_unique<RecordingJoint>(kQ1), std::make_unique<RecordingJoint>(kQ2)},
        node_ends_{bus_.Connect("epos2-1"), bus_.Connect("epos2-2")} {
    if (with_spy) spy_ = std::make_unique<BusSpy>(bus_);
    joints_[0]->target = kCurrent1;
    joints_[0]->other = kCurrent2;
    joints_[1]->target = kCurrent2;
    joints_[1]->other = kCurrent1;
    for (int j = 0; j < 2; ++j) {
      emulators_[j] = std::make_unique<emulation::devices::Epos2NodeEmulator>(
          *node_ends_[j],
          emulation::devices::Epos2EmulatorConfig{.node_id = static_cast<std::uint8_t>(j + 1),
                                                  .units = test::ArmJointUnits()},
          *joints_[j]);
      threads_[j] = std::jthread([e = emulators_[j].get()](std::stop_token st) { e->Run(st); });
    }
    emulation::devices::NetFtBoxEmulator::Options bo;
    bo.port = 0;
    box_ = std::make_unique<emulation::devices::NetFtBoxEmulator>(bo, [](Clock::time_point) {
      return netft::NetFtWrench{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    });
    box_thread_ = std::jthread([this] { box_->Run(); });
    // examples/rigs/emulated_arm.yaml's values, but for the bus (the virtual one: can.uri is a
    // label), the box's port and the real-time privileges (none asked in a test).
    Set("can.uri", "cannelloni:127.0.0.1:20000");
    Set("can.master_node_id", "127");
    Set("can.master_heartbeat_period", "0.01");
    Set("can.sdo_timeout", "1.0");
    Set("joints.mode", "current");
    for (int j = 1; j <= 2; ++j) {
      const std::string J = "joint" + std::to_string(j) + ".";
      Set(J + "epos2.node_id", std::to_string(j));
      Set(J + "epos2.encoder_lines", "500");
      Set(J + "epos2.gear_ratio", "50");
      Set(J + "epos2.torque_constant", "0.0259");
      Set(J + "epos2.gear_efficiency", "0.8");
      Set(J + "epos2.invert_direction", "false");
      Set(J + "epos2.continuous_current_limit", "6.0");
      Set(J + "epos2.output_current_limit", "10.0");
      Set(J + "epos2.max_following_error", "0.2");
      Set(J + "epos2.max_velocity", "5.0");
      Set(J + "epos2.quick_stop_deceleration", "30");
      Set(J + "epos2.heartbeat_period", "0.01");
      Set(J + "epos2.heartbeat_timeout", "0.5");
      Set(J + "epos2.master_heartbeat_timeout", "0.5");
      Set(J + "epos2.status_every_n_syncs", "2");
      Set(J + "epos2.state_transition_timeout", "3.0");
      Set(J + "epos2.boot_timeout", "5.0");
      Set(J + "limits.angle_min", j == 1 ? "-1.8" : "0.6");
      Set(J + "limits.angle_max", j == 1 ? "-0.2" : "3.0");
      Set(J + "limits.velocity", "3.0");
      Set(J + "limits.braking_deceleration", "30");
      Set(J + "limits.current", "8.0");
      Set(J + "limits.setpoint_rate", "20000");
      Set(J + "limits.drive_feedback_age", "0.2");
    }
    Set("netft.address", "127.0.0.1");
    Set("netft.port", std::to_string(box_->port()));
    Set("netft.counts_per_force", "1000000");
    Set("netft.counts_per_torque", "1000000");
    Set("netft.start_timeout", "1.0");
    Set("sensor_to_hand.in_plane", "xy");
    Set("sensor_to_hand.mounting_angle", "0.0");
    Set("sensor_to_hand.sign", "-1");
    Set("tare.when", "disabled");
    Set("tare.duration", "0.2");
    Set("tare.min_samples", "50");
    Set("tare.max_force", "5.0");
    Set("tare.max_torque", "0.3");
    Set("tare.max_spread", "0.5");
    Set("tare.max_velocity", "0.05");
    Set("workspace.x_min", "0.0");
    Set("workspace.x_max", "0.38");
    Set("workspace.y_min", "-0.1");
    Set("workspace.y_max", "0.1");
    Set("limits.contact_force", "140");
    Set("limits.sensor_age", "0.2");
    Set("limits.deadline_misses", "100");
    Set("realtime.pacing", "clock");
    Set("realtime.priority", "0");
    Set("realtime.lock_memory", "false");
    Set("realtime.require", "false");
    Set("start.tolerance", "0.0175");
    Set("stop.ramp", "0.2");
  }
  ~ArmRigOnEmulators() override {
    rig_.reset();  // its Close() while the emulators still run
    box_->RequestStop();
    box_thread_.join();
  }

  void Set(const std::string& key, const std::string& value) { config_.SetValue(key, value); }
  void OpenRig() {
    ASSERT_TRUE(config_.Problems().empty()) << config_.Problems().front();
    rig_ = std::make_unique<JointRig>(config_.rig, config_.Mechanics());
    rig_->Open(bus_.Connect("master"));
    observer_.syncs_sent = [this] { return rig_->master().syncs_sent(); };
  }
  RigRunReport RunFor(double duration) {
    OpenRig();
    loop_ = systems::BuildFeedbackLoop(
        "loop", std::make_unique<ConstantCurrentController>(kCurrent1, kCurrent2),
        rig_->BuildWorld());
    const double start[2] = {kQ1, kQ2};
    return rig_->Run(*loop_, start, duration, false, &observer_, nullptr);
  }
  emulation::devices::Epos2EmulatorSnapshot Node(int j) const { return emulators_[j]->Snapshot(); }
  /// Waits (up to 2 s) until `done` holds: the emulators' threads see the last frames late.
  static bool Eventually(const std::function<bool()>& done) {
    const auto until = Clock::now() + std::chrono::seconds(2);
    while (!done() && Clock::now() < until) std::this_thread::sleep_for(milliseconds(5));
    return done();
  }

  /// A breach of joint `joint` (0 or 1) with `cause`: latched with that joint's node named, the
  /// quick stop in the tick of detection, both drives stopped.
  void ExpectBothStoppedFor(const RigRunReport& r, int joint, SafetyFaultCause cause) {
    ASSERT_EQ(r.outcome, RigRunOutcome::kFault) << r.message;
    EXPECT_EQ(r.fault.cause, cause)
        << safety::SafetyFaultCauseName(r.fault.cause) << ": " << r.fault.message;
    EXPECT_EQ(r.fault_node_id, joint + 1) << r.fault.message;
    EXPECT_TRUE(r.quick_stop_sent);
    EXPECT_EQ(r.quick_stop_tick, r.fault.tick);
    EXPECT_EQ(r.fault_phase, "control");
    EXPECT_EQ(observer_.ticks, r.fault.tick + 1);
    ASSERT_FALSE(r.phases.empty());
    EXPECT_EQ(r.phases.back().name, "stop");
    // The report names both joints' final states, neither enabled.
    EXPECT_NE(r.final_drive_state.find("joint 1 (node 1): "), std::string::npos)
        << r.final_drive_state;
    EXPECT_NE(r.final_drive_state.find("joint 2 (node 2): "), std::string::npos)
        << r.final_drive_state;
    EXPECT_EQ(r.final_drive_state.find("operation enabled"), std::string::npos)
        << r.final_drive_state;
    // And so do the drives themselves: both left "operation enabled" (the quick stop reached
    // the joint that did not breach too), the power stage off.
    for (int j = 0; j < 2; ++j) {
      EXPECT_NE(rig_->drive(j).state(), epos2::Cia402State::kOperationEnabled) << "joint " << j + 1;
      EXPECT_TRUE(Eventually([&] {
        return Node(j).state != epos2::Cia402State::kOperationEnabled;
      })) << "node "
          << j + 1 << " still enabled";
      EXPECT_NE(Node(j).demand.kind, emulation::devices::DriveDemand::Kind::kCurrent)
          << "node " << j + 1 << " still drives its current";
    }
    bool both_reported = true;
    for (const char* who : {"joint 1 (node 1) reached", "joint 2 (node 2) reached"}) {
      bool found = false;
      for (const RigEvent& e : r.events) found = found || e.what.find(who) != std::string::npos;
      both_reported = both_reported && found;
    }
    EXPECT_TRUE(both_reported) << "the stop phase watches both nodes";
  }

  can::VirtualCanBus bus_;
  std::array<std::unique_ptr<RecordingJoint>, 2> joints_;
  std::array<std::unique_ptr<can::CanTransport>, 2> node_ends_;
  std::unique_ptr<BusSpy> spy_;
  std::array<std::unique_ptr<emulation::devices::Epos2NodeEmulator>, 2> emulators_;
  std::array<std::jthread, 2> threads_;
  std::unique_ptr<emulation::devices::NetFtBoxEmulator> box_;
  std::jthread box_thread_;
  ArmRigConfig config_;
  std::unique_ptr<JointRig> rig_;
  std::unique_ptr<systems::Diagram> loop_;
  ArmObserver observer_;
};

TEST_F(ArmRigOnEmulators, ThePreflightReadsAndChecksEachNode) {
  OpenRig();
  ASSERT_EQ(rig_->num_joints(), 2);
  const double start[2] = {kQ1, kQ2};
  const PreflightReport p = rig_->Preflight(start, false);
  ASSERT_TRUE(p.ok()) << p.FirstFailure();
  std::vector<std::string> names;
  std::string configured, not_in_fault;
  for (const PreflightItem& i : p.items) {
    EXPECT_TRUE(i.ok) << i.name << ": " << i.detail;
    names.push_back(i.name);
    if (i.name == "drive found and configured") configured = i.detail;
    if (i.name == "drive not in fault") not_in_fault = i.detail;
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{
                "limits set", "drive found and configured", "drive operational",
                "drive not in fault", "sensor streaming", "joint 1 (node 1) inside its limits",
                "joint 1 (node 1): start angle reachable", "joint 2 (node 2) inside its limits",
                "joint 2 (node 2): start angle reachable", "hand inside the workspace"}));
  // Both nodes found, identified and configured; each one's state read.
  EXPECT_NE(configured.find("node 1 \""), std::string::npos) << configured;
  EXPECT_NE(configured.find("node 2 \""), std::string::npos) << configured;
  EXPECT_NE(configured.find("current"), std::string::npos) << configured;
  EXPECT_NE(not_in_fault.find("joint 1 (node 1): state"), std::string::npos) << not_in_fault;
  EXPECT_NE(not_in_fault.find("joint 2 (node 2): state"), std::string::npos) << not_in_fault;
  // Each joint's angle is its own node's: joint 1 at −π/3 inside [−1.8, −0.2], joint 2 at 2π/3
  // inside [0.6, 3.0].
  for (const PreflightItem& i : p.items) {
    if (i.name == "joint 1 (node 1) inside its limits") {
      EXPECT_NE(i.detail.find("at -1.047"), std::string::npos) << i.detail;
    }
    if (i.name == "joint 2 (node 2) inside its limits") {
      EXPECT_NE(i.detail.find("at 2.094"), std::string::npos) << i.detail;
    }
  }
  // The pre-flight leaves both drives configured, operational and disabled.
  for (int j = 0; j < 2; ++j) {
    const auto s = Node(j);
    EXPECT_EQ(s.nmt_state, canopen::NmtState::kOperational) << "node " << j + 1;
    EXPECT_NE(s.state, epos2::Cia402State::kOperationEnabled) << "node " << j + 1;
    EXPECT_GT(s.sdo_requests, 10u) << "node " << j + 1 << " was configured by SDO";
    EXPECT_EQ(joints_[j]->current_demands.load(), 0) << "node " << j + 1;
  }
}

TEST_F(ArmRigOnEmulators, OneSyncServesBothNodesAndEachGetsItsCurrent) {
  const RigRunReport r = RunFor(0.5);
  ASSERT_EQ(r.outcome, RigRunOutcome::kCompleted) << r.message;
  EXPECT_EQ(r.control_ticks, 501);
  EXPECT_EQ(observer_.ticks, 501);
  EXPECT_FALSE(r.quick_stop_sent);
  EXPECT_EQ(r.fault.cause, SafetyFaultCause::kNone);
  EXPECT_EQ(r.final_drive_state,
            "joint 1 (node 1): switch on disabled; joint 2 (node 2): switch on disabled");
  // Each node's power stage drove its own joint's current, never the other's.
  for (int j = 0; j < 2; ++j) {
    EXPECT_GT(joints_[j]->at_target.load(), 0) << "node " << j + 1;
    EXPECT_EQ(joints_[j]->at_other.load(), 0) << "node " << j + 1;
  }
  // … and each joint moved the way its own current pushes it (+ for joint 1, − for joint 2).
  EXPECT_GT(Node(0).measurement.position_rad, kQ1 + 0.05);
  EXPECT_LT(Node(1).measurement.position_rad, kQ2 - 0.05);
  // One SYNC per control tick: the SYNC after each tick but the last (sent after its OnTick).
  EXPECT_EQ(observer_.syncs_at_last_tick - observer_.syncs_at_start,
            static_cast<std::uint64_t>(observer_.ticks - 1));
  // On the bus, every SYNC is that one (nobody sends another), and each node received every one
  // (both operational from before the first SYNC to after the last): one frame serves both.
  const long sent = static_cast<long>(rig_->master().syncs_sent());
  EXPECT_GE(sent, 501);
  EXPECT_TRUE(Eventually([&] { return spy_->syncs.load() == sent; }))
      << spy_->syncs.load() << " SYNCs on the bus, " << sent << " sent by the master";
  for (int j = 0; j < 2; ++j)
    EXPECT_TRUE(Eventually([&] { return static_cast<long>(Node(j).syncs) == sent; }))
        << "node " << j + 1 << " saw " << Node(j).syncs << " SYNCs of " << sent;
}

TEST_F(ArmRigOnEmulators, ABreachOfEitherJointQuickStopsBoth) {
  // Joint 2's current (−15 mA) accelerates it at 1.55 rad/s²: past 0.3 rad/s at about 0.2 s;
  // joint 1 (1.04 rad/s², limit 3 rad/s) stays inside all its limits.
  Set("joint2.limits.velocity", "0.3");
  const RigRunReport r = RunFor(5.0);
  ExpectBothStoppedFor(r, 1, SafetyFaultCause::kJointVelocity);
  EXPECT_DOUBLE_EQ(r.fault.limit, 0.3);
  EXPECT_GT(r.fault.tick, 100);  // a breach that developed, not a start-up refusal
  EXPECT_LT(r.controller_time_s, 1.0);
}

TEST_F(ArmRigOnEmulators, ABreachOfJoint1QuickStopsBothToo) {
  // Joint 1's current (+10 mA) accelerates it at 1.04 rad/s² from −π/3 towards a limit 0.097 rad
  // above: it (or where it would stop) crosses it at about 0.4 s; joint 2 stays inside its own.
  Set("joint1.limits.angle_max", "-0.95");
  const RigRunReport r = RunFor(5.0);
  ExpectBothStoppedFor(r, 0, SafetyFaultCause::kJointLimit);
  EXPECT_GT(r.fault.tick, 100);
  EXPECT_LT(r.controller_time_s, 1.0);
}

// The robot's own start check: the hand, at the angles read, outside the workspace fails the
// pre-flight (the first tick would trip), naming where the hand is; nothing is enabled.
TEST_F(ArmRigOnEmulators, AHandOutsideTheWorkspaceFailsThePreflight) {
  Set("workspace.x_max", "0.19");  // the start pose puts the hand at (0.2, 0) m
  OpenRig();
  const double start[2] = {kQ1, kQ2};
  const PreflightReport p = rig_->Preflight(start, false);
  ASSERT_FALSE(p.ok());
  ASSERT_FALSE(p.items.empty());
  const PreflightItem& last = p.items.back();
  EXPECT_EQ(last.name, "hand inside the workspace");
  EXPECT_FALSE(last.ok);
  EXPECT_NE(last.detail.find("the hand is at (0.2000, "), std::string::npos) << last.detail;
  EXPECT_NE(last.detail.find("outside the workspace [0.0000, 0.1900]"), std::string::npos)
      << last.detail;
  for (int j = 0; j < 2; ++j)
    EXPECT_NE(Node(j).state, epos2::Cia402State::kOperationEnabled) << "node " << j + 1;
}

// A quick stop whose ramp outlasts the stop's watch (joint 2 at 0.3 rad/s braking at 0.1 rad/s²:
// 3 s against the watch's 1 s): at the end of the watch the rig switches every drive still
// braking off by itself (disable voltage) instead of leaving it powered, and says where each was.
TEST_F(ArmRigOnEmulators, ADriveStillBrakingWhenTheStopsWatchEndsIsSwitchedOff) {
  for (const char* J : {"joint1.", "joint2."}) {
    Set(std::string(J) + "epos2.quick_stop_deceleration", "0.1");
    Set(std::string(J) + "limits.braking_deceleration", "0.1");
    Set(std::string(J) + "limits.angle_min", "-3.0");
    Set(std::string(J) + "limits.angle_max", "3.1");
  }
  Set("joint2.limits.velocity", "0.3");
  const RigRunReport r = RunFor(5.0);
  ASSERT_EQ(r.outcome, RigRunOutcome::kFault) << r.message;
  bool still_braking = false;
  for (const RigEvent& e : r.events)
    still_braking =
        still_braking ||
        e.what.find("joint 2 (node 2) reached \"quick stop active\"") != std::string::npos;
  EXPECT_TRUE(still_braking) << "the watch did not outlast the ramp: the test proves nothing";
  // Switched off at the watch's end, well before the 3 s ramp would have: neither node powered.
  for (int j = 0; j < 2; ++j)
    EXPECT_TRUE(Eventually([&] {
      const epos2::Cia402State st = Node(j).state;
      return st == epos2::Cia402State::kSwitchOnDisabled || st == epos2::Cia402State::kFault;
    })) << "node "
        << j + 1 << " still powered: " << epos2::Cia402StateName(Node(j).state);
}

class QuietArmRig : public ArmRigOnEmulators {
 protected:
  QuietArmRig() : ArmRigOnEmulators(false) {}
};

TEST_F(QuietArmRig, TheControlLoopAllocatesNothingPerTick) {
  observer_.count_allocations = true;
  const RigRunReport r = RunFor(1.0);
  ASSERT_EQ(r.outcome, RigRunOutcome::kCompleted) << r.message;
  EXPECT_EQ(observer_.ticks, 1001);
  // Every tick from the 20th to the last: bus, both drives, the sensor, the loop diagram, the
  // arm's supervisor, both commands, the SYNC — and the emulators' threads alike.
  EXPECT_EQ(observer_.allocations, 0);
  for (int j = 0; j < 2; ++j) EXPECT_GT(joints_[j]->at_target.load(), 0) << "node " << j + 1;
}

}  // namespace
}  // namespace forcesync::hardware::rig
