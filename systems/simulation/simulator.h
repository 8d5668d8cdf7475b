#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include "systems/framework/context.h"
#include "systems/framework/event_executor.h"
#include "systems/framework/system.h"
#include "systems/simulation/integrator.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/monitor.h"
#include "systems/simulation/simulation_status.h"
#include "systems/simulation/simulator_stats.h"

namespace forcesync::systems {

/// Settings of a Simulator: the integrator, its tolerances and steps, and the NaN/Inf checks.
struct SimulatorConfig {
  IntegratorKind integrator = IntegratorKind::kCvodeBdf;
  IntegratorSettings settings;
  /// Check derivatives, the outputs updates change and logged rows for NaN/Inf (cheap).
  bool check_finite = true;
  /// If set, polled (one relaxed load) at every event instant and after every integrator step:
  /// once it reads true the run ends with kInterrupted at the next event instant, after that
  /// instant's events and rows (a signal handler can set it; it must outlive the simulator).
  const std::atomic<bool>* stop_request = nullptr;
};

/// Runs a system with hybrid semantics: the discrete events of each scheduled instant, then the
/// continuous state integrated to the next instant with everything discrete held (zero-order hold).
///
///   AdvanceTo(t_final):
///     Initialize() if not done            // the integrator starts at (t0, x0); schedule from the
///                                         // context's time and phase
///     loop:
///       t = time
///       if events of t not done (Context::EventsDoneAt):
///         if events due at t:
///           EventExecutor::RunEvents(t)   // x⁻ → x⁺: updates in order, outputs re-evaluated
///                                         // after each, then publishes (see EventExecutor)
///           integrator restarts at (t, x⁺) (the right-hand side may jump)
///           monitors run on x⁺            // a monitor may stop the run
///         loggers record their rows due at t, from x⁺ (all outputs current)
///         mark t done
///       if t ≥ t_final: stop
///       integrate towards min(next event, t_final), step by step:
///         after each accepted step: rows due inside the step are recorded from the dense
///         output; monitors run at the step's end
///     every output is evaluated at the final (or last good) instant
///
/// At an event instant, monitors therefore see the post-event state x⁺ (and the pre-event state
/// x⁻ as the end of the step that reached the instant); a logged row at an event instant shows x⁺.
/// A NaN/Inf in derivatives, an update's outputs or a logged row ends the run with kNonFinite
/// naming the block and port; an integrator failure with kIntegratorFailure; a failed allocation
/// (std::bad_alloc, anywhere in the run) with kOutOfMemory; another exception of a block with
/// kBlockError; a stop request (SimulatorConfig::stop_request) with kInterrupted. In every case the
/// context holds the last good instant and what was logged is kept. Stepping allocates nothing.
///
/// Snapshots: everything the run needs to continue is in the Context (its time, the phase of
/// the instant, state, cache), so a Simulator made on a Clone() continues a run exactly where it
/// was taken: bit-identically whenever the integrator was restarting at that instant — at every
/// discrete event, so at every controller tick of a sampled-data loop, and at every step of rk4.
/// (Mid-way between events an error-controlled integrator's step history is not state.)
class Simulator {
 public:
  /// Simulates `system` (a root) in a context of its own, or in `context` (made by the same
  /// system). The simulator keeps a reference to `system`: it must outlive the simulator (as must
  /// loggers; a Logger's rows stay readable after the diagram is gone, but it must not be bound
  /// again).
  explicit Simulator(const System& system, SimulatorConfig config = {});
  Simulator(const System& system, std::unique_ptr<Context> context, SimulatorConfig config = {});
  ~Simulator();

  Context& context() { return *context_; }
  const Context& context() const { return *context_; }
  const SimulatorConfig& config() const { return config_; }

  void AddMonitor(Monitor monitor);
  /// The logger must outlive the simulator.
  void AddLogger(Logger* logger);

  /// Prepares the run from the context's time, phase and state (done by the first AdvanceTo
  /// otherwise). After changing the context's time or state in the middle of a run call it again:
  /// the integrator restarts there; events and rows the context marks done at the current instant
  /// are not repeated. Fixed inputs and parameters may be changed between AdvanceTo calls without
  /// it.
  void Initialize();
  /// Makes the context equal to `snapshot` (a Clone() of a context of the same system) and
  /// Initialize()s: the run continues from the snapshot.
  void ResetTo(const Context& snapshot);
  /// Runs to t_final; events at t_final are processed. Returns how the run ended. Afterwards every
  /// output of the context is evaluated at the final (or last good) instant.
  SimulationStatus AdvanceTo(double t_final);
  /// Runs to t_final like AdvanceTo but leaves the events (and log rows) of t_final pending: the
  /// context then holds the state just before the tick at t_final, the state of the one-tick map
  /// x_k → x_{k+1} that linearisation and finite differences work on (there the held outputs of
  /// the cache are about to be recomputed, so the dynamic-state vector alone determines the run).
  SimulationStatus AdvancePendingTo(double t_final);

  /// Applies `tuner`'s parameter changes at every event instant, before its updates
  /// (EventExecutor::SetParameterTuner); the integrator restarts after the instant as at every
  /// event, so a changed plant parameter takes effect from there. The tuner must have been made
  /// on this simulator's context(); nullptr: none.
  void SetParameterTuner(ParameterTuner* tuner) { events_->SetParameterTuner(tuner); }

  const SimulatorStats& stats() const { return stats_; }

 private:
  class Rhs;
  SimulationStatus Advance(double t_final, bool run_final_events);
  bool ProcessEvents(double t, SimulationStatus* status);
  /// Records the rows due at t; `outputs_current`: every output is evaluated at the context's
  /// (t, x) (right after the instant's events).
  bool LogDue(double t, bool outputs_current, SimulationStatus* status);
  bool LogInside(double t_begin, double t_end, bool include_end, double target,
                 SimulationStatus* status);
  bool RunMonitors(SimulationStatus* status);
  bool CheckRecorded(int logger, int column, double t, SimulationStatus* status);
  bool StopRequested() const {
    return config_.stop_request != nullptr && config_.stop_request->load(std::memory_order_relaxed);
  }
  void SetContextFromIntegrator();
  void SyncStats();

  const System& system_;
  std::unique_ptr<Context> context_;
  SimulatorConfig config_;
  std::unique_ptr<Integrator> integrator_;
  std::unique_ptr<Rhs> rhs_;
  std::vector<Monitor> monitors_;
  std::vector<Logger*> loggers_;
  std::unique_ptr<EventExecutor> events_;
  std::vector<long> next_log_k_;
  bool initialized_ = false;
  SimulatorStats stats_;
  long base_steps_ = 0, base_rhs_ = 0, base_restarts_ = 0;
};

}  // namespace forcesync::systems
