#include "study/loop_run.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>

#include "control/intention_law_registry.h"
#include "diagrams/stability_monitors.h"
#include "systems/simulation/simulator.h"

namespace forcesync::study {
namespace {

// max |f| over the complete windows [kT, (k+1)T) of the run (ComputeForceMetrics' windows).
std::vector<double> PeakPerPeriod(const std::vector<double>& t, const std::vector<double>& f,
                                  double T) {
  std::vector<double> peaks;
  if (t.empty()) return peaks;
  const double t0 = t.front();
  const int windows = static_cast<int>(std::floor((t.back() - t0) / T + 1e-9));
  peaks.assign(static_cast<size_t>(std::max(windows, 0)), 0.0);
  for (size_t i = 0; i < t.size(); ++i) {
    const int k = static_cast<int>(std::floor((t[i] - t0) / T + 1e-9));
    if (k < windows) peaks[k] = std::max(peaks[k], std::abs(f[i]));
  }
  return peaks;
}

/// Whether Theorem 1 is watched on this run by default: a point-to-point run (the theorem's
/// constant intention) of a law registered with it.
bool WatchesTheorem1(const diagrams::RigConfig& config) {
  return config.loop.scenario == diagrams::Scenario::kPointToPoint &&
         config.law().theorem == control::LyapunovTheorem::kTheorem1;
}

systems::SimulationStatus ThrownStatus(bool out_of_memory, const std::string& what) {
  systems::SimulationStatus s;
  s.outcome = out_of_memory ? systems::SimulationStatus::Outcome::kOutOfMemory
                            : systems::SimulationStatus::Outcome::kBlockError;
  s.message = out_of_memory ? "out of memory while building or running the loop"
                            : "the run could not be carried out: " + what;
  return s;
}

}  // namespace

void ComputeRunMetrics(const RigDefinition& rig, RunResult* r) {
  const diagrams::RigConfig& config = *r->config;
  const TrajectoryRoles roles = rig.roles();
  const systems::Logger& log = *r->trajectory;
  if (log.num_rows() > 0 && r->HasColumn(roles.force)) {
    const std::vector<double> t = log.Column("t"), f = log.Column(roles.force);
    analysis::MetricsOptions options;
    options.threshold = config.loop.metrics_threshold;
    const bool periodic = config.loop.scenario == diagrams::Scenario::kPeriodic;
    const double period = periodic ? control::EffectiveLearningPeriod(config.LawContextOf())
                                   : config.EffectiveDuration();
    options.period = period;
    if (log.num_rows() >= 2) {
      r->force = analysis::ComputeForceMetrics(t, f, options);
    } else {
      r->force.initial_value = r->force.final_value = f.front();
      r->force.final_abs = r->force.peak_abs = r->force.rms = std::abs(f.front());
      r->force.threshold = options.threshold;
    }
    if (periodic) r->peak_per_period = PeakPerPeriod(t, f, period);
    r->max_abs_estimate = r->MaxAbsOfColumns(rig.EstimateColumns());
    if (r->HasColumn(roles.position))
      r->final_position = log.at(log.num_rows() - 1, log.ColumnIndex(roles.position));
  }
  r->metrics.clear();
  for (const MetricDefinition& m : rig.Metrics())
    r->metrics.push_back(
        {m.key, log.num_rows() > 0 ? m.compute(*r) : std::numeric_limits<double>::quiet_NaN(),
         m.unit, m.label});
}

RunResult RunLoop(const RigDefinition& rig, const diagrams::RigConfig& config,
                  const LoopRunOptions& options) {
  diagrams::ClosedLoop loop =
      options.world ? rig.BuildLoopWith(config, options.world(config)) : rig.BuildLoop(config);
  RunResult result;
  result.config = config.Clone();
  result.trajectory = std::make_unique<systems::Logger>(config.loop.log_period);
  rig.AddTrajectoryColumns(loop, config, result.trajectory.get());

  systems::SimulatorConfig sim_config;
  sim_config.integrator = config.loop.integrator;
  sim_config.settings = config.loop.settings;
  sim_config.stop_request = options.stop;
  systems::Simulator simulator(*loop.diagram, sim_config);
  simulator.AddLogger(result.trajectory.get());
  const double t_final = config.EffectiveDuration();
  if (options.progress) simulator.AddMonitor(diagrams::ProgressMonitor(options.progress, t_final));
  // Theorem 1 is watched on every point-to-point run of its law (RunResult::theorem1) by the same
  // monitors as monitor.lyapunov; their whole report is kept only when monitor.lyapunov asks for
  // it, and only monitor.lyapunov may stop a run (monitor.stop).
  const bool theorem1 =
      options.watch_theorem1 && WatchesTheorem1(config) && loop.signals.estimate.valid();
  std::unique_ptr<diagrams::StabilityMonitors> stability =
      diagrams::MakeStabilityMonitors(loop, config);
  if (!stability && theorem1) {
    std::unique_ptr<diagrams::RigConfig> watch = config.Clone();
    watch->loop.monitors.stop = false;
    stability = std::make_unique<diagrams::StabilityMonitors>(*loop.diagram, loop.signals, *watch);
  }
  if (stability) stability->AttachTo(simulator, t_final);  // docs/stability_analysis.md
  std::unique_ptr<LiveRun> live;
  if (options.live != nullptr && options.live->tuned()) {
    live = std::make_unique<LiveRun>(*options.live, &simulator.context(),
                                     config.loop.controller_period,
                                     "forcesync simulate --rig " + std::string(rig.name()));
    if (live->tuner() != nullptr) simulator.SetParameterTuner(live->tuner());
    live->AddTrajectoryChannels(result.trajectory.get(), rig.roles());
    live->SetFinalTime(t_final);
    const diagrams::StabilityMonitors* watched =
        config.loop.monitors.lyapunov ? stability.get() : nullptr;
    if (watched != nullptr) live->AddMonitorChannel(config.loop.controller_period);
    if (live->serving())
      simulator.AddMonitor([&live, watched](const systems::Context& context) {
        if (watched != nullptr) {
          const diagrams::StabilityMonitors::Watch w = watched->Current();
          if (w.valid) live->PublishMonitor(w.t, w.v, w.bound);
        }
        live->Pace(context.time());
        return systems::MonitorDecision::Continue();
      });
    live->Start(options.live_started);
  }
  result.status = simulator.AdvanceTo(t_final);
  result.stats = simulator.stats();
  if (live) result.live = live->Finish();
  if (stability) {
    diagrams::StabilityReport report = stability->Report();
    if (theorem1) result.theorem1 = Theorem1CheckOf(report);
    if (config.loop.monitors.lyapunov) result.stability = std::move(report);
  }
  ComputeRunMetrics(rig, &result);
  return result;
}

RunResult RunLoopCatching(const RigDefinition& rig, const diagrams::RigConfig& config,
                          const LoopRunOptions& options) {
  try {
    return RunLoop(rig, config, options);
  } catch (const std::bad_alloc&) {
    RunResult r;
    r.config = config.Clone();
    r.status = ThrownStatus(true, "");
    return r;
  } catch (const std::exception& e) {
    RunResult r;
    r.config = config.Clone();
    r.status = ThrownStatus(false, e.what());
    return r;
  }
}

}  // namespace forcesync::study
