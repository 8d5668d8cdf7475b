#include "study/hardware_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <limits>
#include <set>

#include "analysis/force_metrics.h"
#include "analysis/gnuplot_plot.h"
#include "analysis/json_summary.h"
#include "analysis/write_plots.h"
#include "diagrams/stability_monitors.h"
#include "hardware/realtime/stop_request.h"
#include "hardware/rig/joint_rig.h"
#include "hardware/safety/safety_fault.h"
#include "study/loop_run.h"
#include "study/run_output.h"
#include "study/usage_error.h"
#include "systems/simulation/logger.h"

namespace forcesync::study {

namespace {

namespace fs = std::filesystem;
using hardware::rig::RigRunOutcome;
using hardware::rig::RigRunReport;

// Records the loop's trajectory at its log period from the rig's ticks and, with --live, serves
// the run live (the tuner on the loop's context, applied by the rig's executor at each tick).
class LoggerObserver final : public hardware::rig::RigTickObserver {
 public:
  LoggerObserver(systems::Logger* log, double period, const HardwarePlan& plan,
                 const std::function<void(const std::string&)>& live_started,
                 diagrams::StabilityMonitors* monitors)
      : log_(log), period_(period), plan_(plan), live_started_(live_started), monitors_(monitors) {}
  void Prepare(systems::Context& loop, systems::EventExecutor& executor) override {
    if (!plan_.live.tuned()) return;
    live_ = std::make_unique<LiveRun>(plan_.live, &loop, period_,
                                      "forcesync hardware --rig " + std::string(plan_.rig->name()));
    if (live_->tuner() != nullptr) executor.SetParameterTuner(live_->tuner());
    live_->AddTrajectoryChannels(log_, plan_.rig->roles());
    live_->AddSupervisorChannel(kSupervisorPeriod);
    if (monitors_ != nullptr) live_->AddMonitorChannel(period_);
    live_->SetFinalTime(plan_.controller.config->EffectiveDuration());
    live_->Start(live_started_);
  }
  void OnSupervisor(double time_s, const hardware::safety::SafetyFault& fault) override {
    if (!live_) return;
    const bool ok = fault.cause == hardware::safety::SafetyFaultCause::kNone;
    live_->PublishSupervisor(time_s, ok ? 0 : 1, ok ? "running" : "fault",
                             hardware::safety::SafetyFaultCauseName(fault.cause));
  }
  // After the run: its end on the supervisor's channel, the server stopped, what it recorded.
  LiveOutcome FinishLive(const RigRunReport& report) {
    if (!live_) return {};
    const char* outcome = hardware::rig::RigRunOutcomeName(report.outcome);
    live_->PublishSupervisor(report.controller_time_s,
                             report.outcome == RigRunOutcome::kFault ? 1 : 2,
                             report.outcome == RigRunOutcome::kFault ? "fault" : outcome,
                             hardware::safety::SafetyFaultCauseName(report.fault.cause));
    return live_->Finish();
  }
  void Begin(const systems::Context& loop, long expected_ticks) override {
    log_->Bind(loop);
    if (monitors_ != nullptr)
      monitors_->Start(loop.time(), loop.time() + static_cast<double>(expected_ticks) * period_);
    const double T = log_->period();
    log_->Reserve(static_cast<int>(std::ceil(static_cast<double>(expected_ticks) * period_ / T)) +
                  2);
    next_ = 0;
  }
  void OnTick(const systems::Context& loop) override {
    if (monitors_ != nullptr) {
      (*monitors_)(loop);  // never stops the robot: it reports
      if (live_) {
        const diagrams::StabilityMonitors::Watch w = monitors_->Current();
        if (w.valid) live_->PublishMonitor(w.t, w.v, w.bound);
      }
    }
    const double t = loop.time();
    const double due = static_cast<double>(next_) * log_->period();
    if (t + 1e-9 < due) return;
    // A row with a NaN/Inf is dropped, as the Simulator does: everything logged is finite, and the
    // fault names the value.
    if (log_->Record(loop, t) >= 0) log_->DropLastRow();
    ++next_;
  }

 private:
  // The supervisor's state while it is unchanged: at most every 10 ms of controller time.
  static constexpr double kSupervisorPeriod = 0.01;

  systems::Logger* log_;
  double period_;
  long next_ = 0;
  const HardwarePlan& plan_;
  const std::function<void(const std::string&)>& live_started_;
  diagrams::StabilityMonitors* monitors_;
  std::unique_ptr<LiveRun> live_;
};

systems::SimulationStatus StatusOf(const RigRunReport& report, double time) {
  systems::SimulationStatus s;
  s.time = time;
  switch (report.outcome) {
    case RigRunOutcome::kCompleted:
      s.outcome = systems::SimulationStatus::Outcome::kReachedEnd;
      break;
    case RigRunOutcome::kFault:
      s.outcome = report.fault.cause == hardware::safety::SafetyFaultCause::kNonFinite
                      ? systems::SimulationStatus::Outcome::kNonFinite
                      : systems::SimulationStatus::Outcome::kStoppedByMonitor;
      s.message = report.message;
      break;
    case RigRunOutcome::kOperatorStop:
      s.outcome = systems::SimulationStatus::Outcome::kInterrupted;
      s.message = report.message;
      break;
    default:
      s.outcome = systems::SimulationStatus::Outcome::kBlockError;
      s.message = report.message;
  }
  return s;
}

nlohmann::json StatisticsJson(const hardware::realtime::LatencyStatistics& s) {
  return {{"count", s.count},
          {"p50", FiniteJson(s.p50_us)},
          {"p99", FiniteJson(s.p99_us)},
          {"max", FiniteJson(s.max_us)},
          {"mean", FiniteJson(s.mean_us)}};
}

nlohmann::json PrivilegeJson(const hardware::realtime::PrivilegeOutcome& p) {
  return {{"requested", p.requested}, {"granted", p.granted}, {"detail", p.detail}};
}

std::vector<double> Microseconds(const std::vector<std::int32_t>& ns) {
  std::vector<double> us(ns.size());
  for (size_t i = 0; i < ns.size(); ++i) us[i] = ns[i] / 1000.0;
  return us;
}

}  // namespace

// ----------------------------------------------------------------------------- planning

HardwarePlan PlanHardwareRun(const RigDefinition& rig, const HardwareRequest& request) {
  const RigHardware* hardware = rig.hardware();
  if (hardware == nullptr) {
    std::string with;
    for (const std::string& name : RigRegistry::Global().Names()) {
      const RigDefinition* other = RigRegistry::Global().Find(name);
      if (other != nullptr && other->hardware() != nullptr)
        with += (with.empty() ? "" : ", ") + name;
    }
    throw UsageError("--rig " + std::string(rig.name()) +
                     ": this rig has no robot to run on (its registration declares no hardware); "
                     "simulate it instead; rigs with hardware: " +
                     (with.empty() ? std::string("none") : with));
  }
  if (request.config_file.empty())
    throw UsageError(
        "--config RIG.yaml is required: the rig file names the CAN bus, the drives, the sensor "
        "and the limits (examples/rigs/)");
  if (request.out.empty()) throw UsageError("--out DIR is required");
  // Before anything else: a non-loopback address without its flag is refused before any socket.
  if (request.live_tune && !request.live.serving())
    throw UsageError("--live-tune needs --live [HOST:]PORT");
  CheckLiveRequest(request.live);
  HardwarePlan plan;
  plan.live = request.live;
  plan.live.tune = request.live_tune;
  plan.live.tune_off_reason =
      "setting parameters on hardware needs --live-tune (forcesync hardware --live ... "
      "--live-tune); the parameters are listed and watched only";
  plan.rig = &rig;
  plan.out = request.out;
  plan.dry_run = request.dry_run;
  plan.reset_fault = request.reset_fault;
  plan.plots = request.plots;
  plan.command_line = request.command_line;
  plan.setup = hardware->NewSetup();
  plan.controller.config = rig.NewConfig();
  HardwareSetup& setup = *plan.setup;
  diagrams::RigConfig& c = *plan.controller.config;

  // One request, two tables: a robot key goes to the setup, any other to the controller.
  config::ConfigRequest both;
  both.config_file = request.config_file;
  both.flags = request.flags;
  both.sets = request.sets;
  std::set<std::string> robot_keys;
  config::KeyOrigins origins =
      config::ApplyConfigRequest(both, [&](std::string_view key, std::string_view value) {
        if (setup.HasKey(key)) {
          config::KeyAssignment a = setup.SetValue(key, value);
          robot_keys.insert(a.key);
          return a;
        }
        return c.SetValue(key, value);
      });
  const std::string in_file = request.config_file + ":";
  for (const auto& [key, at] : origins.where) {
    if (robot_keys.count(key)) {
      plan.setup_origin[key] = at;
      continue;
    }
    plan.controller.origin[key] = at;
    if (at.rfind(in_file, 0) == 0 && hardware->IsWorldKey(key))
      plan.unused_world_keys.push_back(key);
  }
  plan.controller.warnings = origins.warnings;
  ValidateConfig(c, plan.controller.origin);
  if (c.loop.monitors.stop)
    throw UsageError(config::WithOrigins(
        "monitor.stop = true is not allowed on hardware: the monitors evaluate V against the "
        "model's human (the robot's is unknown), so they watch and report; the safety "
        "supervisor stops the robot",
        plan.controller.origin));
  if (!request.latency_from.empty())
    plan.latency = ReadMeasuredLatency(request.latency_from, "--latency-from");
  const std::vector<std::string> problems = setup.Problems(c);
  if (!problems.empty()) {
    std::string text = request.config_file + ": the rig is not ready: ";
    for (size_t i = 0; i < problems.size(); ++i)
      text += (i ? "; " : "") + config::WithOrigins(problems[i], plan.setup_origin);
    throw UsageError(text);
  }
  try {
    rig.BuildController(c);  // what Validate() cannot see is refused too
  } catch (const std::exception& e) {
    throw UsageError(std::string("the controller: ") + e.what());
  }
  const std::vector<std::string> unreachable = setup.ReachabilityProblems();
  if (!unreachable.empty()) {
    std::string text;
    for (size_t i = 0; i < unreachable.size(); ++i)
      text += (i ? "; " : "") + config::WithOrigins(unreachable[i], plan.setup_origin);
    throw UsageError(text);
  }
  // The prediction needs only the config: made here, so that a refusal comes before anything is
  // opened.
  plan.margin = PredictStabilityMargin(rig, c, plan.latency ? &*plan.latency : nullptr);
  plan.allow_unstable = request.allow_unstable;
  if (plan.Refused() && !plan.dry_run) return plan;  // refused: nothing is created either
  plan.dir = OutputDirectory::Prepare(plan.out);
  return plan;
}

// ----------------------------------------------------------------------------- running

diagrams::ClosedLoop BuildHardwareLoop(const HardwarePlan& plan) {
  // The same loop as `simulate --rig NAME`: the rig's controller against a world — here the
  // robot's (hardware/world), there the simulated one.
  return plan.rig->BuildLoopWith(*plan.controller.config, plan.setup->BuildWorld());
}

HardwareRunResult RunHardware(HardwarePlan& plan,
                              const std::function<void(const std::string&)>& live_started) {
  const auto start = std::chrono::steady_clock::now();
  HardwareRunResult result;
  const diagrams::RigConfig& config = *plan.controller.config;
  result.run.config = config.Clone();
  result.run.trajectory = std::make_unique<systems::Logger>(config.loop.log_period);
  try {
    plan.setup->Open();
  } catch (const std::exception& e) {
    result.report.outcome = RigRunOutcome::kError;
    result.report.message = std::string("the rig could not be opened: ") + e.what();
    result.run.status = StatusOf(result.report, 0.0);
    return result;
  }
  diagrams::ClosedLoop loop = BuildHardwareLoop(plan);
  systems::Logger& log = *result.run.trajectory;
  plan.rig->AddTrajectoryColumns(loop, config, &log);
  plan.setup->AddTrajectoryColumns(loop, &log);
  // On the robot the world has no intention: the monitors take x_h and θ from the model.
  std::unique_ptr<diagrams::StabilityMonitors> monitors =
      diagrams::MakeStabilityMonitors(loop, config);
  LoggerObserver observer(&log, plan.setup->period(), plan, live_started, monitors.get());
  hardware::realtime::StopRequest stop;
  try {
    result.report = plan.setup->Run(loop, config, plan.reset_fault, &observer, &stop);
  } catch (const std::exception& e) {
    // The live server could not listen (its port taken): the run ends before the drive is
    // enabled (Prepare runs after the pre-flight check, before the enable).
    plan.setup->Close();
    result.report.outcome = RigRunOutcome::kError;
    result.report.message = std::string("the run could not be carried out: ") + e.what();
    result.run.status = StatusOf(result.report, 0.0);
    return result;
  }
  plan.setup->Close();
  result.run.live = observer.FinishLive(result.report);
  if (monitors) result.run.stability = monitors->Report();
  result.run.status = StatusOf(result.report, result.report.controller_time_s);
  ComputeRunMetrics(*plan.rig, &result.run);  // the simulated run's metrics, one path
  result.wake_up_us = Microseconds(result.report.wake_up_ns);
  result.compute_us = Microseconds(result.report.compute_ns);
  result.command_us = Microseconds(result.report.command_ns);
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.run.stats.wall_time = result.wall_time;
  return result;
}

hardware::rig::PreflightReport DryRunHardware(HardwarePlan& plan, std::string* error) {
  try {
    plan.setup->Open();
  } catch (const std::exception& e) {
    if (error) *error = std::string("the rig could not be opened: ") + e.what();
    return {};
  }
  hardware::realtime::StopRequest stop;  // Ctrl-C ends the check where it is, not the process
  hardware::rig::PreflightReport report =
      plan.setup->Preflight(*plan.controller.config, plan.reset_fault, &stop);
  plan.setup->Close();
  return report;
}

// ----------------------------------------------------------------------------- outputs

nlohmann::json PreflightJson(const hardware::rig::PreflightReport& report) {
  nlohmann::json items = nlohmann::json::array();
  for (const auto& i : report.items)
    items.push_back({{"name", i.name}, {"ok", i.ok}, {"detail", i.detail}, {"phase", i.phase}});
  return {{"ok", report.ok()}, {"items", items}, {"first_failure", report.FirstFailure()}};
}

nlohmann::json StopJson(const hardware::rig::RigStopRecord& s) {
  if (!s.requested) return nullptr;
  return {{"signal", s.signal}, {"phase", s.phase}, {"time", s.time_s}, {"action", s.action}};
}

nlohmann::json HardwareReportJson(const RigRunReport& r) {
  using hardware::safety::SafetyFaultCause;
  nlohmann::json j;
  j["outcome"] = hardware::rig::RigRunOutcomeName(r.outcome);
  j["message"] = r.message;
  j["phase"] = r.phase;
  j["stop"] = StopJson(r.stop);
  nlohmann::json phases = nlohmann::json::array();
  for (const auto& p : r.phases)
    phases.push_back({{"name", p.name},
                      {"start", FiniteJson(p.start_s)},
                      {"duration", FiniteJson(p.duration_s)},
                      {"end", p.end}});
  j["phases"] = phases;
  j["control_start_mono"] = r.control_start_monotonic_s;
  if (r.fault.cause != SafetyFaultCause::kNone)
    j["fault"] = {
        {"cause", hardware::safety::SafetyFaultCauseName(r.fault.cause)},
        {"meaning", hardware::safety::SafetyFaultCauseMeaning(r.fault.cause)},
        {"phase", r.fault_phase},
        {"node", r.fault_node_id == 0 ? nlohmann::json(nullptr) : nlohmann::json(r.fault_node_id)},
        {"tick", r.fault.tick},
        {"time", FiniteJson(r.fault.time_s)},
        {"value", FiniteJson(r.fault.value)},
        {"limit", FiniteJson(r.fault.limit)},
        {"message", std::string(r.fault.message)},
        {"reaction",
         "quick stop sent in the tick of detection; fault latched; log "
         "flushed; run ended"}};
  else
    j["fault"] = nullptr;
  j["quick_stop"] = {
      {"sent", r.quick_stop_sent},
      {"tick", r.quick_stop_tick},
      {"same_tick_as_detection", r.quick_stop_sent && r.quick_stop_tick == r.fault.tick}};
  j["final_drive_state"] = r.final_drive_state;
  j["preflight"] = PreflightJson(r.preflight);
  j["tare"] = {{"bias_force", r.tare_bias.force_N},
               {"bias_torque", r.tare_bias.torque_Nm},
               {"spread", r.tare_spread},
               {"samples", r.tare_samples}};
  j["privileges"] = {{"fifo_scheduling", PrivilegeJson(r.privileges.fifo_scheduling)},
                     {"memory_lock", PrivilegeJson(r.privileges.memory_lock)},
                     {"cpu_affinity", PrivilegeJson(r.privileges.cpu_affinity)},
                     {"refused", r.privileges.Refused()}};
  const auto& l = r.latency;
  j["latency"] = {{"unit", "us"},
                  {"ticks", l.ticks},
                  {"wake_up", StatisticsJson(l.wake_up)},
                  {"compute", StatisticsJson(l.compute)},
                  {"command", StatisticsJson(l.command)},
                  {"overruns", l.overruns},
                  {"missed_deadlines", l.missed_deadlines},
                  {"max_consecutive_misses", l.max_consecutive_misses},
                  {"miss_rate", FiniteJson(l.miss_rate)},
                  {"unrecorded", l.unrecorded},
                  {"targets", {{"wake_up_p99", 200.0}, {"miss_rate", 0.001}}},
                  {"targets_met",
                   {{"wake_up_p99", l.ticks > 0 && l.wake_up.p99_us <= 200.0},
                    {"miss_rate", l.ticks > 0 && l.miss_rate < 0.001}}}};
  j["counters"] = {{"control_ticks", r.control_ticks},
                   {"drive_missed_cycles", r.drive_missed_cycles},
                   {"drive_rejected_setpoints", r.drive_rejected_setpoints},
                   {"drive_emcys", r.drive_emcys},
                   {"drive_heartbeat_losses", r.drive_heartbeat_losses},
                   {"sync_timeouts", r.sync_timeouts},
                   {"sensor_records_received", r.sensor.records_received},
                   {"sensor_records_lost", r.sensor.records_lost},
                   {"sensor_records_out_of_order", r.sensor.records_out_of_order},
                   {"sensor_status_flagged_records", r.sensor.status_flagged_records},
                   {"sensor_malformed_datagrams", r.sensor.malformed_datagrams},
                   {"sensor_socket_errors", r.sensor.socket_errors},
                   {"max_sensor_age", FiniteJson(r.max_sensor_age_s)},
                   {"max_drive_feedback_age", FiniteJson(r.max_drive_feedback_age_s)}};
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : r.events) events.push_back({{"t", FiniteJson(e.time_s)}, {"what", e.what}});
  j["events"] = events;
  return j;
}

void WritePreflight(const HardwarePlan& plan, const hardware::rig::PreflightReport& report,
                    const std::string& error) {
  nlohmann::json j;
  j["tool"] = "forcesync";
  j["command_line"] = plan.command_line;
  j["dry_run"] = true;
  j["error"] = error;
  j["phase"] = report.phase;
  j["stop"] = StopJson(report.stop);
  j["preflight"] = PreflightJson(report);
  j["rig"] = std::string(plan.rig->name());
  j["robot"] = plan.setup->KeysJson();
  j["stability_margin"] = StabilityMarginJson(plan.margin);
  j["allow_unstable"] = plan.allow_unstable;
  OutputDirectory dir = plan.dir;
  dir.Wrote("preflight.json");
  j["files"] = dir.written();
  j["removed_stale_files"] = dir.RemoveStale();
  analysis::JsonSummary::WriteTo(j, plan.out / "preflight.json");
}

std::vector<std::string> WriteHardwareRun(const HardwarePlan& plan,
                                          const HardwareRunResult& result) {
  std::vector<std::string> files;
  const RunResult& run = result.run;
  try {
    WriteLoggerCsv(*run.trajectory, plan.out / "trajectory.csv");
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("trajectory: ") + e.what());
  }
  files.push_back("trajectory.csv");
  if (run.live.tuned) {
    WriteParameterChangesCsv(run.live.changes, plan.out / "parameter_changes.csv");
    files.push_back("parameter_changes.csv");
  }
  {
    const fs::path path = plan.out / "latency.csv";
    std::ofstream out(path);
    out << "tick,wake_up_us,compute_us,command_us\n";
    for (size_t k = 0; k < result.wake_up_us.size(); ++k)
      out << k << ',' << result.wake_up_us[k] << ',' << result.compute_us[k] << ','
          << result.command_us[k] << '\n';
    if (!out) throw std::runtime_error("cannot write " + path.string());
    files.push_back("latency.csv");
  }
  std::vector<std::string> plots;
  if (plan.plots && run.trajectory->num_rows() >= 2) {
    plots = plan.rig->WriteRunPlots(run, plan.out);
    if (result.wake_up_us.size() >= 2) {
      std::vector<double> k(result.wake_up_us.size());
      for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<double>(i) * plan.setup->period();
      analysis::GnuplotPlot latency(RunLabel(*run.config) + ": real-time loop");
      latency.panel()
          .SetXLabel("t [s]")
          .SetYLabel("latency [us]")
          .SetLogY()
          .AddSeries("wake-up jitter", k, result.wake_up_us)
          .AddSeries("compute", k, result.compute_us)
          .AddSeries("command sent", k, result.command_us)
          .AddHorizontalLine(200.0, "200 us");
      analysis::WritePlots({{&latency, plan.out / "latency.png"}}, run.config->loop.plots_renderer);
      plots.push_back("latency.png");
    }
  }
  nlohmann::json summary = RunSummaryJson(*plan.rig, run, result.wall_time, plan.command_line);
  summary["world"] = "hardware";
  summary["statistics"] = {{"control_ticks", result.report.control_ticks},
                           {"controller_time", FiniteJson(result.report.controller_time_s)},
                           {"logged_rows", run.trajectory->num_rows()},
                           {"total_wall_time", FiniteJson(result.wall_time)}};
  summary["hardware"] = HardwareReportJson(result.report);
  summary["hardware"]["rig"] = plan.setup->KeysJson();
  summary["hardware"]["unused_world_keys"] = plan.unused_world_keys;
  summary["hardware"]["stability_margin"] = StabilityMarginJson(plan.margin);
  summary["hardware"]["allow_unstable"] = plan.allow_unstable;
  for (const std::string& p : plots) files.push_back(p);
  files.push_back("summary.json");
  summary["plots"] = plots;
  summary["files"] = files;
  OutputDirectory dir = plan.dir;
  for (const std::string& f : files) dir.Wrote(f);
  summary["removed_stale_files"] = dir.RemoveStale();
  analysis::JsonSummary::WriteTo(summary, plan.out / "summary.json");
  return files;
}

}  // namespace forcesync::study
