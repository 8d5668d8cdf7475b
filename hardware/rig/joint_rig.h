#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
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
#include "hardware/rig/rig_phase.h"
#include "hardware/safety/safety_supervisor.h"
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

/// One joint of a robot in the loop: an EPOS2 on a CANopen bus and an ATI Net F/T at the joint,
/// with the safety supervisor between the controller and the motor, run in real time.
///
///   JointRig rig(config);
///   rig.Open();                                   // transports; nothing sent on the bus
///   auto loop = BuildFeedbackLoop("loop", BuildController(), rig.BuildWorld());
///   RigRunReport r = rig.Run(*loop, start_angle, duration, false, &logger_observer, &stop);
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
/// A stop request (StopRequest: Ctrl-C, SIGTERM) is seen within a wake-up or a tick of whatever
/// wait is in progress, and ends the phase it came in: before the drive is enabled the run ends
/// there (nothing was enabled, so nothing is to be stopped: the drive is left as the reset left
/// it); once enabled, the controlled stop follows (stop ramp, then disable); a further request
/// during the stop ramp cuts it short with a quick stop, one during the stop's wait ends the wait.
/// A stop request is the operator's, never a safety fault; the report names the phase
/// (report.stop). The supervisor watches the approach, the tare, the control loop and the stop
/// ramp alike, but for the consecutive deadline-miss limit: that is the control loop's, where the
/// controller's discrete time is real time; the other phases' misses are counted (sync_timeouts in
/// the report), not held against it. A fault latches, quick-stops in the tick of detection and
/// ends the run after the drive's stop was watched (the stop phase). Every end — done, skipped,
/// failed, stopped, fault — is recorded with its phase (report.phases, report.phase,
/// report.fault_phase, the pre-flight items' phase); Run() throws only for misuse
/// (std::logic_error).
///
/// Per joint: the drive's start-up and shut-down work (the boot wait, the configuration, the PDO
/// mapping, NMT start, a fault reset, enable, disable) is done inside its phase for every joint of
/// the rig (StepDrives), a phase being done when every joint is — one joint here; a rig of several
/// drives on one bus reuses the phases as they are.
///
/// The control loop allocates nothing per tick (tests/hardware/rig). One thread.
class JointRig final : public world::CommandGate, public realtime::TickTask {
 public:
  using Clock = std::chrono::steady_clock;
  /// The longest an event-driven phase sleeps between two looks at the stop request.
  static constexpr std::chrono::milliseconds kLongestWait{10};

  /// std::invalid_argument listing every problem of `config`. Opens nothing.
  explicit JointRig(const JointRigConfig& config);
  ~JointRig() override;
  JointRig(const JointRig&) = delete;
  JointRig& operator=(const JointRig&) = delete;

  /// Opens the CAN transport (can::OpenCanTransport), makes the CANopen master and the drive
  /// class, and the Net F/T client's socket. Sends nothing on the CAN bus. Throws can::CanError,
  /// netft::NetFtError or std::invalid_argument naming the device.
  void Open();
  /// The same on a transport opened elsewhere (an in-process VirtualCanBus endpoint, a transport
  /// of the caller's own); can.uri is then only a label.
  void Open(std::unique_ptr<can::CanTransport> transport);
  bool is_open() const { return transport_ != nullptr; }

  /// The robot's world diagram (hardware/world: "joint" and "torque_sensor", the ports of the
  /// simulated wrist world), bound to this rig; after Open().
  std::unique_ptr<systems::Diagram> BuildWorld();

  /// The pre-flight phases on their own: what `forcesync hardware --dry-run` runs. Leaves the
  /// drive configured, operational and disabled when it passes. A stop request (`stop` may be
  /// null) ends it in the phase it came in (report.stop). Never throws for a failed check.
  PreflightReport Preflight(double start_angle_rad, bool reset_fault,
                            realtime::StopRequest* stop = nullptr);

  /// Every phase on `loop`, a diagram without continuous state that contains the world
  /// BuildWorld() made (closed with the controller), for `duration_s` of controller time (ticks
  /// at t = k · period, k = 0 .. round(duration / period)). `observer` and `stop` may be null.
  RigRunReport Run(const systems::Diagram& loop, double start_angle_rad, double duration_s,
                   bool reset_fault, RigTickObserver* observer, realtime::StopRequest* stop);

  /// Stops the sensor's stream and leaves the drive: after a clean end (the pre-flight passed,
  /// no fault) disabled, its watch of our heartbeat off (0x1016:01 = 0, so that a clean exit
  /// does not fault it) and NMT pre-operational; after a pre-flight that began the drive's
  /// configuration but did not pass, an NMT reset communication (the configuration written so
  /// far, the heartbeat watch included, back to the drive's own values, and nothing to wait
  /// for); after a fault, pre-operational with the watch kept (if this process dies, the drive
  /// stops by itself). Safe to call more than once; never throws.
  void Close();

  // world::CommandGate: the supervisor, in the joint block's publish.
  world::CommandDecision Review(double time_s, double setpoint) override;
  void Sent(const world::CommandDecision& decision, bool accepted) override;
  // realtime::TickTask: one tick of the current (periodic) phase.
  realtime::TickResult Tick(const realtime::TickTiming& timing) override;

  const JointRigConfig& config() const { return config_; }
  const safety::SafetySupervisor& supervisor() const { return supervisor_; }
  canopen::CanOpenMaster& master() { return *master_; }
  epos2::Epos2Drive& drive() { return *drive_; }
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
  };
  // One joint of the rig: its drive and the start-up or shut-down operation in flight.
  struct RigJoint {
    epos2::Epos2Drive* drive = nullptr;
    std::unique_ptr<epos2::Epos2Operation> operation;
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
  void BeginRun(realtime::StopRequest* stop, double start_angle_rad, bool reset_fault);
  // After the pre-flight passed: the loop's context, its executor, the latency record.
  void PrepareLoop();

  // ---- the phases' entries and work (event-driven: after every master poll)
  Progress Enter(RigPhase phase, Clock::time_point now);
  Progress Step(RigPhase phase, Clock::time_point now);
  Progress StepDrives(epos2::Epos2Operation::Kind kind, Clock::time_point now);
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
  // Starts `steps` for the drive's node (the phase's SDO reads).
  void StartReads(std::vector<canopen::SdoSequence::Item> steps, Clock::time_point now);

  // ---- the tick
  void AddEvent(double time_s, std::string what);
  double HoldSetpoint() const;
  void DrainMasterEvents(double time_s);
  safety::SafetySample Sample(double time_s, double setpoint, Clock::time_point now) const;
  // The bus part of a tick before the work (clock: poll; sync: SYNC, then wait for the answer).
  void BeginCycle(const realtime::TickTiming& timing, Clock::time_point now);
  // After the work (clock: the SYNC; sync: flush the command).
  void EndCycle();
  void QuickStop(double time_s);
  // Sends the phase's own setpoint (approach, tare, ramp) through the supervisor.
  void SendPhaseSetpoint(double time_s, double setpoint);
  void Fill(RigRunReport* report);
  void Conclude();

  JointRigConfig config_;
  safety::SafetySupervisor supervisor_;
  std::unique_ptr<can::CanTransport> transport_;
  std::unique_ptr<canopen::CanOpenMaster> master_;
  std::unique_ptr<epos2::Epos2Drive> drive_;
  std::unique_ptr<netft::NetFtClient> client_;
  std::unique_ptr<world::JointTorqueSensor> sensor_;
  std::vector<RigJoint> joints_;
  bool preflight_passed_ = false;
  bool configuration_begun_ = false;  // the boot wait sent its NMT reset communication
  bool enabled_ = false;

  // The run in progress (Run, Preflight).
  RigRunReport report_;
  RigPhase phase_ = RigPhase::kNone;
  Clock::time_point run_start_{};
  Clock::time_point phase_start_{};
  Clock::time_point wake_at_ = Clock::time_point::max();  // an event-driven phase's own time
  double start_angle_rad_ = 0.0;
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
  std::uint16_t error_before_reset_ = 0;
  std::uint16_t fault_statusword_ = 0;
  std::string fault_last_error_;
  std::string device_name_;
  std::string drive_error_;  // the failing joint's operation's sentence
  Clock::time_point sensor_deadline_{}, sensor_next_request_{}, sensor_settled_at_{};
  // The stop phase: disable, or (after a fault or an operator's quick stop) watch the drive stop.
  bool watch_stop_ = false;
  Clock::time_point watch_next_sync_{};

  // The current periodic phase.
  long phase_ticks_ = 0;  // ticks the phase runs (control: the controller's ticks)
  double phase_start_value_ = 0.0;
  double phase_end_value_ = 0.0;
  double phase_duration_s_ = 0.0;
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
  double last_sent_setpoint_ = 0.0;
  bool command_refused_ = false;
  bool quick_stop_sent_ = false;
  long quick_stop_tick_ = -1;
  double quick_stop_time_s_ = 0.0;
  const char* fault_phase_ = "";

  // What the master told us during the run (fixed storage: the tick allocates nothing).
  std::uint64_t emcy_count_ = 0;
  std::uint16_t last_emcy_code_ = 0;
  std::uint64_t heartbeat_losses_ = 0;
  bool boot_up_seen_ = false;
  std::array<SeenEvent, 64> seen_{};
  std::size_t seen_count_ = 0;
  std::uint64_t sync_timeouts_ = 0;
  double max_sensor_age_s_ = 0.0;
  double max_feedback_age_s_ = 0.0;
  std::uint64_t missed_cycles_at_start_ = 0;
  std::uint64_t rejected_at_start_ = 0;
};

}  // namespace forcesync::hardware::rig
