#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hardware/can/can_transport.h"
#include "hardware/canopen/canopen_master.h"
#include "hardware/canopen/sdo_sequence.h"
#include "hardware/epos2/epos2_drive.h"
#include "hardware/epos2/epos2_operation.h"
#include "hardware/netft/netft_client.h"
#include "hardware/realtime/real_time_runner.h"
#include "hardware/realtime/stop_request.h"
#include "hardware/realtime/tick_latency_record.h"
#include "hardware/rig/joint_rig_config.h"
#include "hardware/rig/joint_rig_report.h"
#include "hardware/rig/rig_mechanics.h"
#include "hardware/rig/rig_phase.h"
#include "hardware/world/command_gate.h"
#include "hardware/world/joint_torque_sensor.h"
#include "hardware/world/wrench_tare.h"
#include "systems/framework/context.h"
#include "systems/framework/diagram.h"
#include "systems/framework/event_executor.h"

namespace forcesync::hardware::rig {

/// Sees the control loop's context: once before the first tick (to bind a logger, reserve its
/// rows) and after every tick (to record the tick's row). Must not block; OnTick should not
/// allocate.
class RigTickObserver {
 public:
  virtual ~RigTickObserver() = default;
  virtual void Begin(const systems::Context& loop, long expected_ticks) = 0;
  virtual void OnTick(const systems::Context& loop) = 0;
  /// Once, after the approach and the tare, right before the control loop's first tick (not
  /// called if the run ends before it); the first deadline is set after it returns.
  virtual void ControlLoopStarts() {}
  /// Once, before Begin(), with the loop's context and the executor that will tick it: where a
  /// systems::ParameterTuner is attached (EventExecutor::SetParameterTuner), so that its changes
  /// apply at the control ticks' boundaries. Not on the tick's path.
  virtual void Prepare(systems::Context& /*loop*/, systems::EventExecutor& /*executor*/) {}
  /// After every control tick (after the command was sent): the controller's time [s] and the
  /// supervisor's latch (cause kNone while it passes every check). Must not block or allocate.
  virtual void OnSupervisor(double /*time_s*/, const safety::SafetyFault& /*fault*/) {}
};

/// A robot in the loop: its EPOS2 joints on one CANopen bus and an ATI Net F/T, with the safety
/// supervisor between the controller and the motors, run in real time. What the robot is — how
/// many joints, where the sensor sits, which world its controller sees, what the supervisor checks
/// — is its RigMechanics: JointMechanics for one joint with the sensor at it (the wrist; the
/// one-argument constructor), ArmMechanics for the two-link arm with the sensor at the hand.
///
///   JointRig rig(config);                         // or JointRig(config, std::move(mechanics))
///   rig.Open();                                   // transports; nothing sent on the bus
///   auto loop = BuildFeedbackLoop("loop", BuildController(), rig.BuildWorld());
///   RigRunReport r = rig.Run(*loop, start_angles, duration, false, &logger_observer, &stop);
///
/// A run is a sequence of named phases (RigPhase; docs/running_on_the_robot.md, "The phases of a
/// run"), driven by one loop (RunPhases): each phase has its entry (Enter), its work (Step — on
/// every wake-up of an event-driven phase, on every tick of a periodic one), its exit condition
/// (Step says done, or the phase was skipped) and its failure; the next phase follows from how a
/// phase ended (Next):
///   real-time privileges → the pre-flight (limits, boot wait, SDO configuration, PDO mapping,
///   operational, fault check, sensor streaming, joint position) → [tare, tare.when = disabled] →
///   enable → approach (position mode) → [tare, tare.when = enabled] → control → stop ramp → stop.
/// Event-driven phases sleep in ppoll() on the bus (and the sensor) until the master's next
/// deadline, their own (a SYNC cycle, a timeout, a re-sent request), a frame — or kLongestWait;
/// periodic ones tick at the control period on the RealTimeRunner, against absolute deadlines.
///
/// Every joint: the drives' start-up and shut-down work (the boot wait, the configuration with
/// its PDO mapping written and read back, NMT start with the heartbeat consumed per node, a fault
/// reset of the drives found in fault, enable, disable) is done inside its phase for every joint
/// (StepDrives), a phase being done when every joint is; the pre-flight's reads (the last error
/// before the reset, the device name, the 402 state, the position) go to each node in turn, and
/// the robot's own start check follows (RigMechanics::CheckStart: the arm's hand inside its
/// workspace). One SYNC per control tick serves all nodes (in the event-driven enable, disable
/// and fault reset each drive's operation paces its own transitions with its own SYNCs); in sync
/// pacing the tick waits for every node's answer. A
/// breach of any joint's check, either node's EMCY, heartbeat loss or restart, or a stale sensor
/// latches one fault and quick-stops every drive within the tick; the stop phase watches them all
/// and the report names the node (fault_node_id).
///
/// A stop request (StopRequest: Ctrl-C, SIGTERM) is seen within a wake-up or a tick of whatever
/// wait is in progress, and ends the phase it came in: before the drives are enabled the run ends
/// there (nothing was enabled, so nothing is to be stopped: the drives are left as the reset left
/// them); once enabled, the controlled stop follows (stop ramp, then disable); a further request
/// during the stop ramp cuts it short with a quick stop, one during the stop's wait ends the wait.
/// A stop request is the operator's, never a safety fault; the report names the phase
/// (report.stop). The supervisor watches the approach, the tare, the control loop and the stop
/// ramp alike, but for the consecutive deadline-miss limit: that is the control loop's, where the
/// controller's discrete time is real time; the other phases' misses are counted (sync_timeouts in
/// the report), not held against it. A fault latches, quick-stops in the tick of detection and
/// ends the run after the drives' stop was watched (the stop phase). Every end — done, skipped,
/// failed, stopped, fault — is recorded with its phase (report.phases, report.phase,
/// report.fault_phase, the pre-flight items' phase); Run() throws only for misuse
/// (std::logic_error).
///
/// The control loop allocates nothing per tick (tests/hardware/rig). One thread.
class JointRig final : public world::CommandGate, public realtime::TickTask {
 public:
  using Clock = std::chrono::steady_clock;
  /// The longest an event-driven phase sleeps between two looks at the stop request.
  static constexpr std::chrono::milliseconds kLongestWait{10};

  /// One joint with the sensor at it (JointMechanics of config.drive, config.limits,
  /// config.mapping). std::invalid_argument listing every problem of `config`. Opens nothing.
  explicit JointRig(const JointRigConfig& config);
  /// The robot `mechanics` describes, on the bus, sensor and run settings of `config` (its drive,
  /// limits and mapping are not read: the mechanics' joints are the rig's).
  /// std::invalid_argument listing every problem of those settings
  /// (JointRigConfig::CommonProblems). Opens nothing.
  JointRig(const JointRigConfig& config, std::unique_ptr<RigMechanics> mechanics);
  ~JointRig() override;
  JointRig(const JointRig&) = delete;
  JointRig& operator=(const JointRig&) = delete;

  /// Opens the CAN transport (can::OpenCanTransport), makes the CANopen master and each joint's
  /// drive class, and the Net F/T client's socket. Sends nothing on the CAN bus. Throws
  /// can::CanError, netft::NetFtError or std::invalid_argument naming the device.
  void Open();
  /// The same on a transport opened elsewhere (an in-process VirtualCanBus endpoint, a transport
  /// of the caller's own); can.uri is then only a label.
  void Open(std::unique_ptr<can::CanTransport> transport);
  bool is_open() const { return transport_ != nullptr; }

  /// The robot's world diagram (RigMechanics::BuildWorld: the ports of the rig's simulated world),
  /// bound to this rig; after Open().
  std::unique_ptr<systems::Diagram> BuildWorld();

  /// The pre-flight phases on their own: what `forcesync hardware --dry-run` runs, with the
  /// controller's start angle of each joint [rad]. Leaves the drives configured, operational and
  /// disabled when it passes. A stop request (`stop` may be null) ends it in the phase it came in
  /// (report.stop). Never throws for a failed check (std::invalid_argument for a wrong number of
  /// start angles).
  PreflightReport Preflight(std::span<const double> start_angles_rad, bool reset_fault,
                            realtime::StopRequest* stop = nullptr);
  PreflightReport Preflight(double start_angle_rad, bool reset_fault,
                            realtime::StopRequest* stop = nullptr) {
    return Preflight(std::span<const double>(&start_angle_rad, 1), reset_fault, stop);
  }

  /// Every phase on `loop`, a diagram without continuous state that contains the world
  /// BuildWorld() made (closed with the controller), for `duration_s` of controller time (ticks
  /// at t = k · period, k = 0 .. round(duration / period)). `observer` and `stop` may be null.
  RigRunReport Run(const systems::Diagram& loop, std::span<const double> start_angles_rad,
                   double duration_s, bool reset_fault, RigTickObserver* observer,
                   realtime::StopRequest* stop);
  RigRunReport Run(const systems::Diagram& loop, double start_angle_rad, double duration_s,
                   bool reset_fault, RigTickObserver* observer, realtime::StopRequest* stop) {
    return Run(loop, std::span<const double>(&start_angle_rad, 1), duration_s, reset_fault,
               observer, stop);
  }

  /// Stops the sensor's stream, disables any drive whose power stage may still be on (a stop that
  /// did not finish), and leaves each drive: after a clean end (the pre-flight passed, no fault,
  /// every drive seen off) disabled, its watch of our heartbeat off (0x1016:01 = 0, so that a clean
  /// exit does not fault it) and NMT pre-operational; after a pre-flight that began the drive's
  /// configuration but did not pass, an NMT reset communication (the configuration written so
  /// far, the heartbeat watch included, back to the drive's own values, and nothing to wait
  /// for); after a fault, pre-operational with the watch kept (if this process dies, the drive
  /// stops by itself). Safe to call more than once; never throws.
  void Close();

  // world::CommandGate: the supervisor, in the joint block's publish.
  world::CommandDecision Review(double time_s, std::span<const double> setpoints) override;
  void Sent(const world::CommandDecision& decision, std::span<const double> setpoints,
            bool accepted) override;
  // realtime::TickTask: one tick of the current (periodic) phase.
  realtime::TickResult Tick(const realtime::TickTiming& timing) override;

  const JointRigConfig& config() const { return config_; }
  const RigMechanics& mechanics() const { return *mechanics_; }
  int num_joints() const { return static_cast<int>(mechanics_->joints().size()); }
  canopen::CanOpenMaster& master() { return *master_; }
  /// Joint j's drive; after Open().
  epos2::Epos2Drive& drive(int j = 0) { return *drives_.at(j); }
  world::JointTorqueSensor& sensor() { return *sensor_; }

 private:
  // How a phase ended.
  enum class PhaseEnd : std::uint8_t { kDone, kSkipped, kFailed, kStopped, kFault };
  // What a phase's work says after a wake-up or a tick.
  enum class Progress : std::uint8_t { kContinue, kDone, kSkipped, kFailed };
  struct SeenEvent {
    double time_s;
    canopen::MasterEventKind kind;
    std::uint16_t code;
    std::uint8_t node;
  };
  // One joint of the rig: its drive, the start-up or shut-down operation in flight, and what the
  // run found and did on it.
  struct RigJoint {
    epos2::Epos2Drive* drive = nullptr;
    std::unique_ptr<epos2::Epos2Operation> operation;
    std::uint8_t node_id = 0;
    epos2::Epos2Mode mode = epos2::Epos2Mode::kPosition;
    safety::SetpointKind kind = safety::SetpointKind::kPosition;
    std::string name;  // "" for a one-joint rig, else "joint J (node N)"
    double start_rad = 0.0;
    double last_sent = 0.0;
    double phase_start_value = 0.0, phase_end_value = 0.0;
    // The pre-flight's reads.
    std::uint16_t error_before_reset = 0;
    bool in_fault = false;
    std::uint16_t statusword = 0;
    std::string last_error;
    std::string device_name;
    // What the master told us during the run.
    std::uint64_t emcy_count = 0;
    std::uint16_t last_emcy_code = 0;
    std::uint64_t heartbeat_losses = 0;
    bool boot_up_seen = false;
    std::uint64_t missed_cycles_at_start = 0, rejected_at_start = 0;
  };

  // ---- the loop of phases
  void RunPhases(RigPhase first, RigPhase last);
  PhaseEnd RunPhase(RigPhase phase);
  PhaseEnd RunEventDrivenPhase(RigPhase phase);
  PhaseEnd RunPeriodicPhase(RigPhase phase);
  RigPhase Next(RigPhase phase, PhaseEnd end) const;
  bool StopRequested(RigPhase phase) const;
  // Records a stop request that ended `phase`, and does what that phase's stop needs at once.
  void NoteStop(RigPhase phase, Clock::time_point now);
  // Sleeps until `until`, a frame on the bus (or a record, with `sensor`), or a signal.
  void WaitForWork(Clock::time_point until, bool sensor);
  double SinceRunStart(Clock::time_point t) const;
  // The time of an event: since the control loop's start, or −1 before it.
  double ControlTime(Clock::time_point now) const;
  void BeginRun(realtime::StopRequest* stop, std::span<const double> start_angles_rad,
                bool reset_fault);
  // After the pre-flight passed: the loop's context, its executor, the latency record.
  void PrepareLoop();

  // ---- the phases' entries and work (event-driven: after every master poll)
  Progress Enter(RigPhase phase, Clock::time_point now);
  Progress Step(RigPhase phase, Clock::time_point now);
  // `only_in_fault`: the joints the fault check found in fault. `every_joint`: a failed joint's
  // operation does not end the others' (the disable); the phase fails once all have ended.
  Progress StepDrives(epos2::Epos2Operation::Kind kind, Clock::time_point now,
                      bool only_in_fault = false, bool every_joint = false);
  Progress StepBootWait(Clock::time_point now);
  Progress StepSdoConfiguration(Clock::time_point now);
  Progress StepFaultCheck(Clock::time_point now);
  Progress StepSensorStreaming(Clock::time_point now);
  Progress StepJointPosition(Clock::time_point now);
  Progress StepStop(Clock::time_point now);
  Progress FinishEnable(Clock::time_point now);
  Progress EnterApproach();
  // The tare's record; for a tare that ran to its end, its check (a pre-flight item).
  PhaseEnd FinishTare(PhaseEnd end);
  // ---- the periodic phases' ticks
  Progress TickControl();
  Progress TickProfile();  // approach and stop ramp: the precomputed setpoint
  Progress TickTare();

  // ---- pre-flight items and failures
  bool AddItem(RigPhase phase, std::string name, bool ok, std::string detail);
  void Failure(RigRunOutcome outcome, std::string message);
  // Starts `steps` for the node of joint read_joint_ (the phase's SDO reads).
  void StartReads(std::vector<canopen::SdoSequence::Item> steps, Clock::time_point now);
  // Moves the phase's reads to the next joint; false when every joint was read.
  bool NextJointReads(std::vector<canopen::SdoSequence::Item> steps, Clock::time_point now);

  // ---- the tick
  void AddEvent(double time_s, std::string what);
  double HoldSetpoint(const RigJoint& j) const;
  void DrainMasterEvents(double time_s);
  void FillSample(const RigJoint& j, double time_s, double setpoint, Clock::time_point now,
                  safety::SafetySample* s) const;
  // The bus part of a tick before the work (clock: poll; sync: SYNC, then wait for the answer).
  void BeginCycle(const realtime::TickTiming& timing, Clock::time_point now);
  // After the work (clock: the SYNC; sync: flush the command).
  void EndCycle();
  void QuickStop(double time_s);
  // Sends the phase's own setpoints (approach, tare, ramp: setpoints_) through the supervisor.
  void SendPhaseSetpoints(double time_s);
  void Fill(RigRunReport* report);
  void Conclude();

  JointRigConfig config_;
  std::unique_ptr<RigMechanics> mechanics_;
  std::unique_ptr<can::CanTransport> transport_;
  std::unique_ptr<canopen::CanOpenMaster> master_;
  std::vector<std::unique_ptr<epos2::Epos2Drive>> drives_;
  std::unique_ptr<netft::NetFtClient> client_;
  std::unique_ptr<world::JointTorqueSensor> sensor_;
  std::vector<RigJoint> joints_;
  bool preflight_passed_ = false;
  bool configuration_begun_ = false;  // the boot wait sent its NMT reset communication
  bool enabled_ = false;
  // The stop did not see every drive switch off (a disable failed, the quick stop's watch ran
  // out): Close() disables what is still powered and keeps every drive's watch of our heartbeat.
  bool stop_incomplete_ = false;

  // The run in progress (Run, Preflight).
  RigRunReport report_;
  RigPhase phase_ = RigPhase::kNone;
  Clock::time_point run_start_{};
  Clock::time_point phase_start_{};
  Clock::time_point wake_at_ = Clock::time_point::max();  // an event-driven phase's own time
  double duration_s_ = 0.0;
  bool reset_fault_ = false;
  bool failed_ = false;
  RigRunOutcome failure_outcome_ = RigRunOutcome::kError;
  std::string failure_message_;
  std::string ended_in_;  // the phase a failure or a stop request ended
  RigPhase last_phase_ = RigPhase::kNone;
  bool privileges_requested_ = false;
  realtime::StopRequest* stop_ = nullptr;
  std::uint64_t stop_requests_at_phase_start_ = 0;
  const systems::Diagram* loop_ = nullptr;
  std::unique_ptr<systems::Context> context_;
  std::unique_ptr<systems::EventExecutor> executor_;
  std::unique_ptr<realtime::TickLatencyRecord> record_;
  RigTickObserver* observer_ = nullptr;
  long control_ticks_ = 0;
  // The pre-flight's reads and what they found.
  std::unique_ptr<canopen::SdoSequence> reads_;
  int read_stage_ = 0;
  std::size_t read_joint_ = 0;
  std::string drive_error_;  // the failing joint's operation's sentence
  Clock::time_point sensor_deadline_{}, sensor_next_request_{}, sensor_settled_at_{};
  // The stop phase: disable, or (after a fault or an operator's quick stop) watch the drive stop.
  bool watch_stop_ = false;
  Clock::time_point watch_next_sync_{};

  // The current periodic phase.
  long phase_ticks_ = 0;  // ticks the phase runs (control: the controller's ticks)
  double phase_duration_s_ = 0.0;
  // Per tick, fixed size from Open(): each joint's setpoint and sample (the tick allocates
  // nothing).
  std::vector<double> setpoints_;
  std::vector<double> angles_;  // the pre-flight's reading of each joint [rad]
  std::vector<safety::SafetySample> samples_;
  PhaseEnd tick_end_ = PhaseEnd::kDone;
  world::WrenchTare tare_;
  std::uint32_t tare_last_sequence_ = 0;
  double tare_max_velocity_ = 0.0;
  bool tare_powered_ = false;

  // The tick being run.
  long tick_ = 0;
  double tick_time_s_ = 0.0;
  long consecutive_misses_ = 0;
  bool sync_missed_ = false;
  Clock::time_point control_start_{};
  bool command_refused_ = false;
  bool quick_stop_sent_ = false;
  long quick_stop_tick_ = -1;
  double quick_stop_time_s_ = 0.0;
  const char* fault_phase_ = "";

  // What the master told us during the run (fixed storage: the tick allocates nothing).
  std::array<SeenEvent, 64> seen_{};
  std::size_t seen_count_ = 0;
  std::uint64_t sync_timeouts_ = 0;
  double max_sensor_age_s_ = 0.0;
  double max_feedback_age_s_ = 0.0;
};

}  // namespace forcesync::hardware::rig
