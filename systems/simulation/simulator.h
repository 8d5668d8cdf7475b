#pragma once

#include <limits>
#include <memory>
#include <vector>

#include "systems/framework/context.h"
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
  /// Check derivatives, updated discrete states and their outputs for NaN/Inf (cheap; on by
  /// default).
  bool check_finite = true;
};

/// Runs a system with hybrid semantics. At each scheduled time t = offset + k·period:
///   1. all outputs are evaluated at (t, x);
///   2. the due periodic updates run one after another in the root's update order (a block runs
///   after
///      the blocks whose updates change its inputs; ties and loops by the order blocks were added),
///      and after each, the outputs it affects are re-evaluated, so a later update sees the values
///      of an earlier one of the same instant — as a real controller loop computes one tick;
///   3. the integrator is re-initialised (the right-hand side may jump), monitors run, loggers
///   record.
/// Between events the continuous state is integrated with the discrete state held (zero-order
/// hold), the monitors running after every accepted step. Stepping allocates nothing.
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

  /// Prepares the run from the context's time and state (done by the first AdvanceTo otherwise).
  /// After changing the continuous state in the middle of a run call it again: the integrator
  /// restarts there; events and rows already handled at the current instant are not repeated.
  /// Fixed inputs and parameters may be changed between AdvanceTo calls without it.
  void Initialize();
  /// Runs to t_final; events at t_final are processed. Returns how the run ended. Afterwards every
  /// output of the context is evaluated at the final (or last good) instant.
  SimulationStatus AdvanceTo(double t_final);

  const SimulatorStats& stats() const { return stats_; }

 private:
  class Rhs;
  double NextEventTime() const;
  bool ProcessEvents(double t, SimulationStatus* status);
  bool LogDue(double t, SimulationStatus* status);
  bool LogInside(double t_begin, double t_end, bool include_end, double target,
                 SimulationStatus* status);
  bool RunMonitors(SimulationStatus* status);
  bool CheckRecorded(int logger, int column, double t, SimulationStatus* status);
  void SetContextFromIntegrator();
  void SyncStats();

  const System& system_;
  std::unique_ptr<Context> context_;
  SimulatorConfig config_;
  std::unique_ptr<Integrator> integrator_;
  std::unique_ptr<Rhs> rhs_;
  std::vector<Monitor> monitors_;
  std::vector<Logger*> loggers_;
  std::vector<long> next_log_k_;
  std::vector<long> next_group_k_;
  std::vector<int> due_;
  std::vector<double> scratch_;
  bool initialized_ = false;
  double handled_time_ = -std::numeric_limits<double>::infinity();  ///< events and rows done
  SimulatorStats stats_;
  long base_steps_ = 0, base_rhs_ = 0, base_restarts_ = 0;
};

}  // namespace forcesync::systems
