#include "study/hardware_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <limits>

#include "analysis/force_metrics.h"
#include "analysis/gnuplot_plot.h"
#include "analysis/json_summary.h"
#include "analysis/write_plots.h"
#include "diagrams/wrist_controller.h"
#include "diagrams/wrist_loop.h"
#include "hardware/realtime/stop_request.h"
#include "hardware/rig/joint_rig.h"
#include "hardware/safety/safety_fault.h"
#include "study/run_output.h"
#include "study/usage_error.h"
#include "study/wrist_study.h"
#include "systems/simulation/logger.h"

namespace forcesync::study {

namespace {

namespace fs = std::filesystem;
using hardware::rig::JointRigConfig;
using hardware::rig::RigRunOutcome;
using hardware::rig::RigRunReport;

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

bool IsRigKey(const std::string& key) {
  const size_t dot = key.find('.');
  const std::string section = key.substr(0, dot);
  for (const std::string& s : JointRigConfig::Sections())
    if (section == s) return true;
  return false;
}

// Controller keys that describe only the simulated world: the robot has its own.
bool IsWorldKey(const std::string& key) {
  for (const char* prefix : {"human.", "joint.", "motor.", "sensor.", "integrator"})
    if (key.rfind(prefix, 0) == 0) return true;
  return key.rfind("drive.", 0) == 0 && key != "drive.mode";
}

hardware::epos2::Epos2Mode DriveModeOf(plants::Epos2OperatingMode m) {
  switch (m) {
    case plants::Epos2OperatingMode::kVelocity:
      return hardware::epos2::Epos2Mode::kVelocity;
    case plants::Epos2OperatingMode::kCurrent:
      return hardware::epos2::Epos2Mode::kCurrent;
    case plants::Epos2OperatingMode::kPosition:
      break;
  }
  return hardware::epos2::Epos2Mode::kPosition;
}

// Appends where each rig key a problem names was set.
std::string WithOrigin(const std::string& problem,
                       const std::map<std::string, std::string>& origin) {
  std::string where;
  for (const auto& [key, at] : origin) {
    const size_t p = problem.find(key);
    if (p == std::string::npos) continue;
    const size_t end = p + key.size();
    if (end < problem.size() &&
        (std::isalnum(static_cast<unsigned char>(problem[end])) || problem[end] == '_'))
      continue;
    where += (where.empty() ? "" : ", ") + key + " set by " + at;
  }
  return where.empty() ? problem : problem + " (" + where + ")";
}

// Records the loop's trajectory at its log period from the rig's ticks.
class LoggerObserver final : public hardware::rig::RigTickObserver {
 public:
  explicit LoggerObserver(systems::Logger* log) : log_(log) {}
  void Begin(const systems::Context& loop, long expected_ticks) override {
    log_->Bind(loop);
    const double T = log_->period();
    log_->Reserve(static_cast<int>(std::ceil(static_cast<double>(expected_ticks) * 1e-3 / T)) +
                  static_cast<int>(expected_ticks) + 2);
    next_ = 0;
  }
  void OnTick(const systems::Context& loop) override {
    const double t = loop.time();
    const double due = static_cast<double>(next_) * log_->period();
    if (t + 1e-9 < due) return;
    // A row with a NaN/Inf is dropped, as the Simulator does: everything logged is finite, and the
    // fault names the value.
    if (log_->Record(loop, t) >= 0) log_->DropLastRow();
    ++next_;
  }

 private:
  systems::Logger* log_;
  long next_ = 0;
};

double MaxAbsColumn(const systems::Logger& log, const std::string& name) {
  const auto& names = log.column_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) return 0.0;
  const int c = log.ColumnIndex(name);
  double worst = 0.0;
  for (int r = 0; r < log.num_rows(); ++r) {
    const double v = std::abs(log.at(r, c));
    if (!(v <= worst)) worst = v;
  }
  return worst;
}

// The metrics of diagrams::RunWristCase, over the hardware's trajectory ("tau" = the measured
// torque: a robot knows no other).
void ComputeMetrics(diagrams::WristCaseResult* r) {
  const systems::Logger& log = *r->trajectory;
  if (log.num_rows() == 0) return;
  const std::vector<double> t = log.Column("t"), tau = log.Column("tau");
  analysis::MetricsOptions options;
  options.threshold = r->config.torque_threshold;
  const bool periodic = r->config.scenario == diagrams::Scenario::kPeriodic;
  if (periodic) options.period = r->config.EffectiveLearningPeriod();
  if (log.num_rows() >= 2) {
    r->torque = analysis::ComputeForceMetrics(t, tau, options);
  } else {
    r->torque.initial_value = r->torque.final_value = tau.front();
    r->torque.final_abs = r->torque.peak_abs = r->torque.rms = std::abs(tau.front());
  }
  if (periodic) {
    const double T = r->config.EffectiveLearningPeriod();
    const int windows = static_cast<int>(std::floor((t.back() - t.front()) / T + 1e-9));
    r->peak_torque_per_period.assign(static_cast<size_t>(std::max(windows, 0)), 0.0);
    for (size_t i = 0; i < t.size(); ++i) {
      const int k = static_cast<int>(std::floor((t[i] - t.front()) / T + 1e-9));
      if (k < windows)
        r->peak_torque_per_period[k] = std::max(r->peak_torque_per_period[k], std::abs(tau[i]));
    }
  }
  const std::vector<double> theta = log.Column("theta"), theta_r = log.Column("theta_r");
  for (size_t i = 0; i < theta.size(); ++i) {
    const double e = std::abs(theta_r[i] - theta[i]);
    if (!(e <= r->max_tracking_error)) r->max_tracking_error = e;
  }
  r->max_abs_current = MaxAbsColumn(log, "current");
  for (const char* name : {"xh_hat", "ch_hat", "k1_hat", "k2_hat"}) {
    const double v = MaxAbsColumn(log, name);
    if (!(v <= r->max_abs_estimate)) r->max_abs_estimate = v;
  }
  r->final_angle = theta.back();
}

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
          {"p50", Finite(s.p50_us)},
          {"p99", Finite(s.p99_us)},
          {"max", Finite(s.max_us)},
          {"mean", Finite(s.mean_us)}};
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

HardwarePlan PlanHardwareRun(const HardwareRequest& request) {
  if (request.config_file.empty())
    throw UsageError(
        "--config RIG.yaml is required: the rig file names the CAN bus, the drive, "
        "the sensor and the limits (examples/rigs/)");
  if (request.out.empty()) throw UsageError("--out DIR is required");
  HardwarePlan plan;
  plan.out = request.out;
  plan.dry_run = request.dry_run;
  plan.reset_fault = request.reset_fault;
  plan.plots = request.plots;
  plan.command_line = request.command_line;
  diagrams::WristLoopConfig& c = plan.controller.config;
  JointRigConfig& rig = plan.rig;

  auto apply = [&](const std::string& key, const std::string& value, const std::string& where,
                   bool from_file) {
    try {
      if (IsRigKey(key)) {
        rig.SetValue(key, value);
        plan.rig_origin[key] = where;
      } else {
        c.SetValue(key, value);
        plan.controller.origin[key] = where;
        if (from_file && IsWorldKey(key)) plan.unused_world_keys.push_back(key);
      }
    } catch (const std::exception& e) {
      throw UsageError(where + ": " + e.what());
    }
  };
  for (const YamlItem& item : ReadYamlConfig(request.config_file))
    apply(item.key, item.value, request.config_file + ":" + std::to_string(item.line), true);
  for (const FlagValue& f : request.flags) apply(f.key, f.value, f.flag + " " + f.value, false);
  for (const std::string& set : request.sets) {
    const size_t eq = set.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--set '" + set + "': expected KEY=VALUE (e.g. --set limits.velocity=1.5)");
    apply(set.substr(0, eq), set.substr(eq + 1), "--set " + set, false);
  }

  ValidateConfig(c, plan.controller.origin);
  rig.SetDriveMode(DriveModeOf(c.drive_mode));
  rig.period_s = c.controller_period;
  const std::vector<std::string> problems = rig.Problems();
  if (!problems.empty()) {
    std::string text = request.config_file + ": the rig is not ready: ";
    for (size_t i = 0; i < problems.size(); ++i)
      text += (i ? "; " : "") + WithOrigin(problems[i], plan.rig_origin);
    throw UsageError(text);
  }
  try {
    diagrams::BuildWristController(c);  // what Validate() cannot see is refused too
  } catch (const std::exception& e) {
    throw UsageError(std::string("the controller: ") + e.what());
  }
  const std::vector<std::string> unreachable = hardware::rig::ReachabilityProblems(rig);
  if (!unreachable.empty()) {
    std::string text;
    for (size_t i = 0; i < unreachable.size(); ++i)
      text += (i ? "; " : "") + WithOrigin(unreachable[i], plan.rig_origin);
    throw UsageError(text);
  }
  PrepareOutputDirectory(plan.out);
  return plan;
}

// ----------------------------------------------------------------------------- running

diagrams::WristLoop BuildHardwareWristLoop(const diagrams::WristLoopConfig& config,
                                           hardware::rig::JointRig& rig) {
  // The same loop as `simulate --rig wrist`: BuildWristController against a world — here the
  // robot's (hardware/world), there the simulated wrist (diagrams/wrist_world).
  return diagrams::BuildWristLoop(
      config, [&](const diagrams::WristLoopConfig&) { return rig.BuildWorld(); });
}

HardwareRunResult RunHardware(const HardwarePlan& plan) {
  const auto start = std::chrono::steady_clock::now();
  HardwareRunResult result;
  const diagrams::WristLoopConfig& config = plan.controller.config;
  result.run.config = config;
  result.run.trajectory = std::make_unique<systems::Logger>(config.log_period);
  hardware::rig::JointRig rig(plan.rig);
  try {
    rig.Open();
  } catch (const std::exception& e) {
    result.report.outcome = RigRunOutcome::kError;
    result.report.message = std::string("the rig could not be opened: ") + e.what();
    result.run.status = StatusOf(result.report, 0.0);
    return result;
  }
  diagrams::WristLoop loop = BuildHardwareWristLoop(config, rig);
  systems::Logger& log = *result.run.trajectory;
  loop.AddTrajectoryColumns(&log);
  for (const char* name : {"drive_state", "sensor_age", "contact_force"})
    log.AddPort(loop.world->GetOutputPort<double>(name), name);
  LoggerObserver observer(&log);
  hardware::realtime::StopRequest stop;
  result.report = rig.Run(*loop.diagram, config.StartAngle(), config.EffectiveDuration(),
                          plan.reset_fault, &observer, &stop);
  rig.Close();
  result.run.status = StatusOf(result.report, result.report.controller_time_s);
  ComputeMetrics(&result.run);
  result.wake_up_us = Microseconds(result.report.wake_up_ns);
  result.compute_us = Microseconds(result.report.compute_ns);
  result.command_us = Microseconds(result.report.command_ns);
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.run.stats.wall_time = result.wall_time;
  return result;
}

hardware::rig::PreflightReport DryRunHardware(const HardwarePlan& plan, std::string* error) {
  hardware::rig::JointRig rig(plan.rig);
  try {
    rig.Open();
  } catch (const std::exception& e) {
    if (error) *error = std::string("the rig could not be opened: ") + e.what();
    return {};
  }
  hardware::realtime::StopRequest stop;  // Ctrl-C ends the check where it is, not the process
  hardware::rig::PreflightReport report =
      rig.Preflight(plan.controller.config.StartAngle(), plan.reset_fault, &stop);
  rig.Close();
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

nlohmann::json RigKeysJson(const JointRigConfig& rig) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& k : rig.Keys()) {
    char* end = nullptr;
    const double v = std::strtod(k.value.c_str(), &end);
    const bool number = !k.value.empty() && end == k.value.c_str() + k.value.size();
    j[k.key] = number ? nlohmann::json(v) : nlohmann::json(k.value);
  }
  j["epos2.mode"] = std::string(hardware::epos2::Epos2ModeName(rig.drive.mode));
  return j;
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
                      {"start", Finite(p.start_s)},
                      {"duration", Finite(p.duration_s)},
                      {"end", p.end}});
  j["phases"] = phases;
  j["control_start_mono"] = r.control_start_monotonic_s;
  if (r.fault.cause != SafetyFaultCause::kNone)
    j["fault"] = {{"cause", hardware::safety::SafetyFaultCauseName(r.fault.cause)},
                  {"meaning", hardware::safety::SafetyFaultCauseMeaning(r.fault.cause)},
                  {"phase", r.fault_phase},
                  {"tick", r.fault.tick},
                  {"time", Finite(r.fault.time_s)},
                  {"value", Finite(r.fault.value)},
                  {"limit", Finite(r.fault.limit)},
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
                  {"miss_rate", Finite(l.miss_rate)},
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
                   {"max_sensor_age", Finite(r.max_sensor_age_s)},
                   {"max_drive_feedback_age", Finite(r.max_drive_feedback_age_s)}};
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : r.events) events.push_back({{"t", Finite(e.time_s)}, {"what", e.what}});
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
  j["rig"] = RigKeysJson(plan.rig);
  analysis::JsonSummary::WriteTo(j, plan.out / "preflight.json");
}

std::vector<std::string> WriteHardwareRun(const HardwarePlan& plan,
                                          const HardwareRunResult& result) {
  std::vector<std::string> files;
  const diagrams::WristCaseResult& run = result.run;
  try {
    run.trajectory->WriteCsv((plan.out / "trajectory.csv").string());
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("trajectory: ") + e.what());
  }
  files.push_back("trajectory.csv");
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
    plots = WriteWristRunPlots(run, plan.out);
    if (result.wake_up_us.size() >= 2) {
      std::vector<double> k(result.wake_up_us.size());
      for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<double>(i) * plan.rig.period_s;
      analysis::GnuplotPlot latency(WristRunLabel(run.config) + ": real-time loop");
      latency.panel()
          .SetXLabel("t [s]")
          .SetYLabel("latency [us]")
          .SetLogY()
          .AddSeries("wake-up jitter", k, result.wake_up_us)
          .AddSeries("compute", k, result.compute_us)
          .AddSeries("command sent", k, result.command_us)
          .AddHorizontalLine(200.0, "200 us");
      analysis::WritePlots({{&latency, plan.out / "latency.png"}}, run.config.plots_renderer);
      plots.push_back("latency.png");
    }
  }
  nlohmann::json summary = WristRunSummaryJson(run, result.wall_time, plan.command_line);
  summary["world"] = "hardware";
  summary["statistics"] = {{"control_ticks", result.report.control_ticks},
                           {"controller_time", Finite(result.report.controller_time_s)},
                           {"logged_rows", run.trajectory->num_rows()},
                           {"total_wall_time", Finite(result.wall_time)}};
  summary["hardware"] = HardwareReportJson(result.report);
  summary["hardware"]["rig"] = RigKeysJson(plan.rig);
  summary["hardware"]["unused_world_keys"] = plan.unused_world_keys;
  for (const std::string& p : plots) files.push_back(p);
  files.push_back("summary.json");
  summary["plots"] = plots;
  summary["files"] = files;
  analysis::JsonSummary::WriteTo(summary, plan.out / "summary.json");
  return files;
}

}  // namespace forcesync::study
