#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "live/foxglove_server.h"
#include "live/live_sink.h"
#include "systems/framework/context.h"
#include "systems/framework/parameter_tuner.h"
#include "systems/simulation/logger.h"

namespace forcesync::study {

struct TrajectoryRoles;

/// The live part of a run command as it is asked for: `--live [HOST:]PORT`,
/// `--live-allow-non-loopback`, `--live-tune` (hardware), `--live-speed` and `--live-wait`
/// (simulate) and `--set-at T:NAME=VALUE` (simulate). docs/live.md, "The commands".
struct LiveRequest {
  std::string address;              ///< --live's argument ("8765", "127.0.0.1:0"); empty: none
  bool allow_non_loopback = false;  ///< --live-allow-non-loopback
  /// Whether a live client may set parameters; when false, tune_off_reason is what a client that
  /// tries is told (hardware without --live-tune).
  bool tune = true;
  std::string tune_off_reason;
  std::vector<std::string> set_at;  ///< --set-at T:NAME=VALUE, in the order given
  /// --live-speed: run time per wall time while serving (1: real time; 0: as fast as possible).
  /// Only a simulation can be paced; the robot runs in real time anyway.
  double speed = 1.0;
  /// --live-wait N: the run starts once N clients are connected (or after kWaitLimit).
  int wait_clients = 0;

  /// The longest a run waits for --live-wait's clients [s].
  static constexpr double kWaitLimit = 30.0;
  /// The most clients --live-wait may ask for.
  static constexpr int kMaxWaitClients = 16;

  bool serving() const { return !address.empty(); }
  /// The run gets a systems::ParameterTuner: served live, or changes scheduled with --set-at.
  bool tuned() const { return serving() || !set_at.empty(); }
};

/// Checks the request's own arguments before anything exists (config::UsageError, one sentence
/// naming the flag, the value and what is allowed): the address's form, a non-loopback address
/// without --live-allow-non-loopback (live::ValidateFoxgloveServerOptions), --live-speed ≥ 0 and
/// finite, --live-wait in [0, kMaxWaitClients] and only with --live. Returns the server's options
/// (no tuner yet). Opens nothing.
live::FoxgloveServerOptions CheckLiveRequest(const LiveRequest& request);

/// Checks every --set-at against the parameters of `context` (a context of the loop the run will
/// tick, at its defaults) and the run's length: the form T:NAME=VALUE, a known parameter, a value
/// in its range, 0 ≤ T ≤ duration [s]. config::UsageError naming the text and what is allowed.
void CheckSetAt(const std::vector<std::string>& set_at, systems::Context* context,
                double tick_period, double duration);

/// The changes applied during a run, as summary.json's `parameter_changes`: [{t, name, old, new}].
nlohmann::json ParameterChangesJson(const std::vector<systems::ParameterChange>& changes);
/// Writes `changes` as CSV "t,name,old,new" (numbers in their shortest exact form, so that
/// `--set-at t:name=new` gives back the very value). Throws std::runtime_error naming the file.
void WriteParameterChangesCsv(const std::vector<systems::ParameterChange>& changes,
                              const std::filesystem::path& path);
/// A live server's counters as summary.json's `live`: {address, published, dropped_in_queue,
/// sent, clients_total, clients: [{id, remote, sent, dropped}]}.
nlohmann::json LiveCountersJson(const std::string& address, const live::LiveCounters& counters);

/// What the live part of a run leaves for its summary (RunResult::live_outcome).
struct LiveOutcome {
  bool tuned = false;  ///< the run had a tuner (parameter_changes.csv is written)
  std::vector<systems::ParameterChange> changes;
  std::string address;                         ///< "ws://127.0.0.1:8765/" ("" without a server)
  std::optional<live::LiveCounters> counters;  ///< with a server
};

/// The live part of one run, for any loop that ticks a context (the Simulator of `simulate`, the
/// robot's executor of `hardware`, the emulator's world): a systems::ParameterTuner on the loop's
/// context (the --set-at changes scheduled, setting refused when the request says so) and, with
/// --live, a live::FoxgloveServer with a live::LiveSink offering it:
/// - "/trajectory/interaction": the rig's role columns (force, position, velocity, intention,
///   command: those the trajectory has), and every column in groups of 16
///   ("/trajectory/<first column>"), each row as it is logged;
/// - "/monitor/lyapunov" {V, bound} (AddMonitorChannel), "/supervisor/state" {code, state, fault}
///   (AddSupervisorChannel), "/world/state" (AddChannel), "/run/progress" (SetFinalTime).
/// Threads: build the channels and Start() before the run; the Publish* calls are the run's
/// thread's (lock-free, allocation-free); Finish() after it.
class LiveRun {
 public:
  /// Makes the tuner on `context` (null: no parameters, e.g. the emulator's world) if
  /// request.tuned(), and the server (validated; not yet listening) if request.serving().
  /// Throws config::UsageError for a bad request (CheckLiveRequest, a --set-at refused).
  LiveRun(const LiveRequest& request, systems::Context* context, double tick_period,
          std::string server_name);
  ~LiveRun();
  LiveRun(const LiveRun&) = delete;
  LiveRun& operator=(const LiveRun&) = delete;

  bool serving() const { return server_ != nullptr; }
  /// The tuner (null without one).
  systems::ParameterTuner* tuner() { return tuner_.get(); }
  /// The sink (null without a server).
  live::LiveSink* sink() { return sink_.get(); }

  /// The trajectory's channels from `logger` (its columns added; bound or not): every row it
  /// records is published. Nothing without a server.
  void AddTrajectoryChannels(systems::Logger* logger, const TrajectoryRoles& roles);
  /// "/monitor/lyapunov" {V, bound} [V's unit], at most every `min_period` of run time [s].
  void AddMonitorChannel(double min_period);
  void PublishMonitor(double t, double v, double bound);
  /// "/supervisor/state" {code (0 running, 1 fault, 2 ended), state, fault}, at most every
  /// `min_period` of run time [s] while the state is unchanged.
  void AddSupervisorChannel(double min_period);
  void PublishSupervisor(double t, int code, std::string_view state, std::string_view fault);
  /// A free-form channel (live::LiveSink::AddChannel); −1 without a server.
  int AddChannel(std::string topic, std::string schema_name, std::vector<live::LiveField> fields,
                 double min_period);
  void Publish(int channel, double t, std::span<const double> numbers);
  /// "/run/progress" with every row (live::LiveSink::SetFinalTime).
  void SetFinalTime(double t_final);

  /// Starts the server (std::runtime_error naming the address if it cannot be bound), hands its
  /// start message to `say`, then waits for request.wait_clients clients (at most kWaitLimit,
  /// then 0.3 s for them to subscribe). Nothing without a server.
  void Start(const std::function<void(const std::string&)>& say);
  /// Sleeps until run time `t` is due at request.speed × real time from the first call (the run's
  /// thread; nothing without a server or at speed 0).
  void Pace(double t);
  /// After the run: gives the server 0.2 s to send what is queued, stops it and returns the
  /// changes and the counters.
  LiveOutcome Finish();

 private:
  LiveRequest request_;
  std::unique_ptr<systems::ParameterTuner> tuner_;
  std::unique_ptr<live::FoxgloveServer> server_;
  std::unique_ptr<live::LiveSink> sink_;
  int monitor_ = -1;
  int supervisor_ = -1;
  int last_supervisor_code_ = -1;
  bool paced_ = false;
  std::chrono::steady_clock::time_point pace_start_{};
  double pace_t0_ = 0.0;
};

}  // namespace forcesync::study
