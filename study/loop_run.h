#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "diagrams/progress_callback.h"
#include "study/live_run.h"
#include "study/rig_definition.h"
#include "study/run_result.h"

namespace forcesync::study {

/// How RunLoop runs besides its config.
struct LoopRunOptions {
  /// Called about every simulated second (may be empty).
  diagrams::ProgressCallback progress;
  /// The simulator's stop request: setting it ends the run at the next tick (kInterrupted).
  const std::atomic<bool>* stop = nullptr;
  /// Watch Theorem 1 on a point-to-point run of a law registered with it even without
  /// monitor.lyapunov (RunResult::theorem1; the sweeps' verdicts read it).
  bool watch_theorem1 = true;
  /// The world the controller runs against instead of the rig's simulated one (a user's model of
  /// their robot, a test's ideal drive): built from the config, with the rig's boundary (the
  /// controller's port names). Empty = RigDefinition::BuildWorld.
  std::function<std::unique_ptr<systems::Diagram>(const diagrams::RigConfig&)> world;
  /// --live, --set-at (study::LiveRun; null: neither): a parameter tuner on the run's context and
  /// a live server publishing the trajectory's rows, the monitors' V(t) and bound
  /// (monitor.lyapunov) and the progress, the run paced at its speed.
  const LiveRequest* live = nullptr;
  /// Given the live server's start message (where it listens) once it listens.
  std::function<void(const std::string&)> live_started;
};

/// One run of `rig`'s loop: builds it (RigDefinition::BuildLoop, or BuildLoopWith options.world),
/// logs the rig's columns at
/// log.period, attaches the Lyapunov monitors (monitor.lyapunov; diagrams/stability_monitors.h)
/// and simulates it for config.EffectiveDuration() with the config's integrator, then computes the
/// metrics (ComputeRunMetrics); with options.live, served live as it runs (RunResult::live
/// records the parameter changes and the server's counters). A run that ends early (NaN, integrator
/// failure, a block error, a stop request) still returns what was logged, with `status` saying why;
/// the metrics then cover what exists. Throws what building the loop throws for a bad config
/// (std::invalid_argument, systems::ParameterError, systems::DiagramError).
RunResult RunLoop(const RigDefinition& rig, const diagrams::RigConfig& config,
                  const LoopRunOptions& options = {});

/// The same that never throws: an exception while building or running becomes the result's status
/// (std::bad_alloc: kOutOfMemory, anything else: kBlockError), what was logged kept.
RunResult RunLoopCatching(const RigDefinition& rig, const diagrams::RigConfig& config,
                          const LoopRunOptions& options = {});

/// The metrics of a run from its trajectory, the same for a simulated run and a run on the robot:
/// the interaction force's (RunResult::force, peak_per_period), the estimates' largest magnitude,
/// the final position and the rig's own (RigDefinition::Metrics).
void ComputeRunMetrics(const RigDefinition& rig, RunResult* result);

}  // namespace forcesync::study
