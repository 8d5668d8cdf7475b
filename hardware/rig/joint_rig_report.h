#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hardware/netft/netft_client.h"
#include "hardware/realtime/real_time_privileges.h"
#include "hardware/realtime/tick_latency_record.h"
#include "hardware/safety/safety_fault.h"

namespace forcesync::hardware::rig {

/// One item of the pre-flight check.
struct PreflightItem {
  std::string name;  ///< "drive found", "drive configured", "sensor streaming", …
  bool ok = false;
  std::string detail;  ///< what was found (or why it failed)
  std::string phase;   ///< the phase that decided it (RigPhaseName: "boot wait", "tare", …)
};

/// A stop request (Ctrl-C, SIGTERM, or StopRequest::Request()) as a run saw it.
struct RigStopRecord {
  bool requested = false;
  int signal = 0;       ///< SIGINT 2, SIGTERM 15; 0 when the caller asked (Request())
  std::string phase;    ///< the phase it came in
  double time_s = 0.0;  ///< when the rig saw it, since the run (or the check) began [s]
  /// What the rig did about it: "nothing was enabled: …", "controlled stop: …", "quick stop: …".
  std::string action;
};

/// One phase of a run as it went, for the record.
struct RigPhaseRecord {
  std::string name;         ///< RigPhaseName
  double start_s = 0.0;     ///< since the run began [s]
  double duration_s = 0.0;  ///< [s]
  /// "done", "skipped" (nothing to do), "failed", "stopped" (a stop request), "fault" (the
  /// safety supervisor tripped).
  std::string end;
};

/// The pre-flight check, item by item, in the order they ran (a failed item ends the check).
struct PreflightReport {
  std::vector<PreflightItem> items;
  /// The phase the check ended in (RigPhaseName; "joint position" when it passed).
  std::string phase;
  RigStopRecord stop;  ///< a stop request ended it (stop.requested)
  bool ok() const;
  /// "name: detail" of the first failed item ("" if none).
  std::string FirstFailure() const;
};

/// How a hardware run ended.
enum class RigRunOutcome {
  kCompleted,        ///< the controller ran its whole duration; controlled stop, drive disabled
  kOperatorStop,     ///< Ctrl-C (or SIGTERM): controlled stop, drive disabled
  kFault,            ///< the safety supervisor latched a fault: quick stop sent in that tick
  kPreflightFailed,  ///< a start-up check failed (nothing was enabled, or the joint was held)
  kError,            ///< the rig failed otherwise (a transport error, a start-up failure)
};
const char* RigRunOutcomeName(RigRunOutcome outcome);

/// Something the rig saw or did during a run, for its record (time from the start of the control
/// loop; negative before it).
struct RigEvent {
  double time_s = 0.0;
  std::string what;
};

/// Everything a hardware run reports besides the logged trajectory.
struct RigRunReport {
  RigRunOutcome outcome = RigRunOutcome::kError;
  std::string message;        ///< one sentence: how it ended
  safety::SafetyFault fault;  ///< the latched fault (cause kNone if none)
  /// The phase it was detected in: "approach", "tare", "control" or "stop ramp"; the fault's time
  /// counts from that phase's start (the control loop's is the controller's time).
  std::string fault_phase;
  /// The node whose drive or check latched the fault (its EMCY, lost heartbeat, restart, a
  /// breach of its limits); 0 for the robot's own causes (the sensor, the hand, the loop) or none.
  int fault_node_id = 0;
  /// The phase the run ended in: the one a failure, a fault or a stop request ended, or the last
  /// one ("stop") of a completed run.
  std::string phase;
  RigStopRecord stop;                  ///< a stop request, if one came (stop.requested)
  std::vector<RigPhaseRecord> phases;  ///< every phase the run went through, in order
  bool quick_stop_sent = false;
  long quick_stop_tick = -1;  ///< the tick the quick stop went out in
  /// The drive's state after the stop; with several, "joint J (node N): state" of each, ";
  /// "-joined.
  std::string final_drive_state;
  PreflightReport preflight;
  realtime::RealTimePrivilegeReport privileges;
  realtime::TickLatencySummary latency;  ///< of the control loop
  /// The control loop's per-tick timing [ns] (TickLatencyRecord): wake-up, compute, command.
  std::vector<std::int32_t> wake_up_ns, compute_ns, command_ns;
  long control_ticks = 0;
  double controller_time_s = 0.0;  ///< the controller's time at its last tick
  /// CLOCK_MONOTONIC [s] of the control loop's t = 0 (its first deadline), to line the run up
  /// with other logs on this machine (the rig emulator's `mono`); 0 if the loop did not start.
  double control_start_monotonic_s = 0.0;

  // Tare.
  netft::NetFtWrench tare_bias;
  double tare_spread = 0.0;
  double tare_joint_torque_nm = 0.0;  ///< the bias about the joint axis (the mapping of tare_bias)
  long tare_samples = 0;

  // Counters over the control loop.
  std::uint64_t drive_missed_cycles = 0;  ///< SYNCs whose TPDO1 was late
  std::uint64_t drive_rejected_setpoints = 0;
  std::uint64_t drive_emcys = 0;
  std::uint64_t drive_heartbeat_losses = 0;
  std::uint64_t sync_timeouts = 0;  ///< sync pacing: answers that did not come in time
  netft::NetFtClientStats sensor;   ///< records lost, out of order, status flagged, …
  double max_sensor_age_s = 0.0;
  double max_drive_feedback_age_s = 0.0;

  std::vector<RigEvent> events;  ///< the supervisor's and the rig's record, in order
};

}  // namespace forcesync::hardware::rig
