#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hardware/rig/joint_rig_report.h"
#include "study/config_loader.h"
#include "study/live_run.h"
#include "study/output_directory.h"
#include "study/rig_definition.h"
#include "study/rig_hardware.h"
#include "study/run_result.h"
#include "study/stability_margin.h"

namespace forcesync::study {

/// One `forcesync hardware` run as it is asked for: the rig file (the robot's keys and the
/// controller keys of `simulate --rig NAME`), the explicit flags, the --set assignments (either
/// kind of key), where the files go, and what to do.
struct HardwareRequest {
  std::string config_file;        ///< the rig YAML; required
  std::vector<FlagValue> flags;   ///< --scenario, --controller, --duration (controller keys)
  std::vector<std::string> sets;  ///< "key=value", robot or controller keys
  std::filesystem::path out;      ///< the output directory; required
  bool dry_run = false;           ///< the pre-flight check only
  bool reset_fault = false;       ///< a drive found in fault may be reset (an explicit act)
  bool plots = true;
  std::vector<std::string> command_line;
  /// --live, --live-allow-non-loopback (its `tune` is not read: live_tune decides).
  LiveRequest live;
  /// --live-tune: a live client may set the controller's parameters (refused without it).
  bool live_tune = false;
  /// --latency-from FILE|DIR: the predicted margin at the p99 command latency of a previous
  /// run's latency.csv instead of the rig file's timing ("" = the rig file's).
  std::string latency_from;
  /// --allow-unstable: run (or pass the dry run) although the prediction says unstable.
  bool allow_unstable = false;
};

/// A request checked as a whole, before anything is opened: the controller's config (validated,
/// the controller built once), the robot's (complete and consistent, its addresses reachable),
/// the output directory prepared.
struct HardwarePlan {
  const RigDefinition* rig = nullptr;
  ResolvedConfig controller;
  std::unique_ptr<HardwareSetup> setup;
  std::map<std::string, std::string> setup_origin;  ///< robot key → "FILE:LINE" / "--set …"
  /// Controller keys set in the file that describe the simulated world (human.*, joint.*, …):
  /// the robot does not use them (said, not refused: the same file can serve the emulator).
  std::vector<std::string> unused_world_keys;
  std::filesystem::path out;
  /// `out` prepared as `simulate`'s (OutputDirectory): what the previous run there wrote and this
  /// one does not rewrite is removed when this one's summary (or preflight.json) is written.
  OutputDirectory dir;
  bool dry_run = false;
  bool reset_fault = false;
  bool plots = true;
  std::vector<std::string> command_line;
  LiveRequest live;  ///< checked (CheckLiveRequest)
  /// The predicted stability margin of the configured loop (PredictStabilityMargin), computed
  /// while planning, before anything is opened: Refused() says whether the run must not start.
  StabilityMargin margin;
  std::optional<MeasuredLatency> latency;  ///< --latency-from, read
  bool allow_unstable = false;
  /// Predicted unstable and not allowed (--allow-unstable): exit 3, margin.Refusal() says why.
  bool Refused() const { return margin.Refuses() && !allow_unstable; }
};

/// Resolves and checks `request` for `rig` (precedence: defaults < the rig file < flags < --set).
/// Every problem is a UsageError with one sentence naming the key, the value, what is allowed and
/// where it was set: a rig without a robot, a missing file, an unknown key, a missing or wrong
/// limit, an address this machine cannot reach, monitor.stop (the monitors watch the robot, the
/// safety supervisor stops it), a latency file that cannot be read. Then the stability margin is
/// predicted (plan.margin; a few seconds of simulation). Nothing is opened or sent; the output
/// directory is created last (not for a run that plan.Refused(), which the caller ends; a dry run
/// still writes its preflight.json).
HardwarePlan PlanHardwareRun(const RigDefinition& rig, const HardwareRequest& request);

/// The outcome of a hardware run: the run in the shape of a simulated one (its trajectory and
/// the same metrics, computed by the same function: ComputeRunMetrics), the robot's report, the
/// wall time and the per-tick latencies.
struct HardwareRunResult {
  RunResult run;
  hardware::rig::RigRunReport report;
  double wall_time = 0.0;  ///< [s], the whole run including start-up and stop
  /// Per control tick [µs]: wake-up jitter, compute time, time to command sent.
  std::vector<double> wake_up_us, compute_us, command_us;
};

/// The loop a hardware run ticks: the very controller `simulate --rig NAME` runs
/// (RigDefinition::BuildLoopWith) with the robot's world (the setup opened) in place of the
/// simulated one.
diagrams::ClosedLoop BuildHardwareLoop(const HardwarePlan& plan);

/// Opens the robot, builds the loop (BuildHardwareLoop) and runs it (HardwareSetup::Run), Ctrl-C
/// being a controlled stop. With monitor.lyapunov, the stability monitors run on the loop's ticks
/// (diagrams::StabilityMonitors by hand: f measured, x_h and θ the model's; run.stability). A
/// failure to open a device is an outcome (kError) with its message, not an exception. With
/// plan.live serving: once the pre-flight check passed and the loop's context exists, a live server
/// (study::LiveRun) with a parameter tuner applied at the control ticks (setting refused unless
/// plan.live.tune), publishing the trajectory's rows, the supervisor's state after every control
/// tick, and the progress; `live_started` is given its start message. The changes and the counters
/// are in the result's run.live.
HardwareRunResult RunHardware(HardwarePlan& plan,
                              const std::function<void(const std::string&)>& live_started = {});

/// `--dry-run`: opens the robot and runs the pre-flight check only; Ctrl-C (SIGINT, SIGTERM)
/// ends it in the phase it came in (report.stop).
hardware::rig::PreflightReport DryRunHardware(HardwarePlan& plan, std::string* error);

/// Writes DIR/trajectory.csv, DIR/latency.csv, DIR/summary.json and the plots (the rig's, as
/// `simulate` draws them, plus latency.png), through the output directory's rule (the previous
/// run's stale files removed); returns the file names. Throws std::runtime_error naming the file.
std::vector<std::string> WriteHardwareRun(const HardwarePlan& plan,
                                          const HardwareRunResult& result);
/// DIR/preflight.json of a dry run (with the predicted stability margin), through the same rule (a
/// previous run's trajectory and summary removed and listed in its `removed_stale_files`).
void WritePreflight(const HardwarePlan& plan, const hardware::rig::PreflightReport& report,
                    const std::string& error);

/// The "hardware" section of summary.json: outcome, the fault with its cause and the tick of the
/// quick stop, the pre-flight check, the tare, the real-time privileges, the latency statistics
/// (with the targets p99 ≤ 200 µs and misses < 0.1 %), the counters, the supervisor's record.
nlohmann::json HardwareReportJson(const hardware::rig::RigRunReport& report);
nlohmann::json PreflightJson(const hardware::rig::PreflightReport& report);
/// A stop request as the run saw it (null if none came): signal, phase, time, action.
nlohmann::json StopJson(const hardware::rig::RigStopRecord& stop);

}  // namespace forcesync::study
