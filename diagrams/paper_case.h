#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "analysis/force_metrics.h"
#include "diagrams/paper_loop_config.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulation_status.h"
#include "systems/simulation/simulator_stats.h"

namespace forcesync::diagrams {

/// The outcome of one run of the paper's loop: the logged trajectory (PaperLoop's columns), how the
/// run ended, the simulator's statistics and the metrics of EQUATIONS §8.
struct PaperCaseResult {
  PaperLoopConfig config;
  systems::SimulationStatus status;
  systems::SimulatorStats stats;
  std::unique_ptr<systems::Logger> trajectory;
  /// Metrics of f [N] over the logged samples (threshold 0.1 N; windows of the learning period T
  /// for the periodic scenario, of the run for the others).
  analysis::ForceMetrics force;
  double max_joint_error = 0.0;   ///< max |e1|, |e2| [rad] over the run
  double max_abs_estimate = 0.0;  ///< max |x̂_h|, |ĉ_h|, |k̂1|, |k̂2|, |Υ̂_i| over the run
  double final_x = 0.0;           ///< tip x at the end [m]
};

/// Called with (t, t_final) about every simulated second, for progress output.
using ProgressCallback = std::function<void(double t, double t_final)>;

/// Builds the loop of `config`, simulates it for config.EffectiveDuration() and computes the
/// metrics. A run that ends early (NaN, integrator failure, a block error) still returns what was
/// logged, with `status` saying why; metrics are then computed over what exists.
PaperCaseResult RunPaperCase(const PaperLoopConfig& config, const ProgressCallback& progress = {});

}  // namespace forcesync::diagrams
