#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "diagrams/rig_config.h"

namespace forcesync::study {

/// What one run may cost, checked before it starts (RunBudget::Check). The per-second rates are
/// bounded by the keys' own ranges (controller.period ≥ 1e-6 s: at most 1e6 ticks per simulated
/// second; integrator.fixed_step and max_step ≥ 1e-7 s: at most 1e7 steps) and the duration by
/// run.duration's (≤ 1e6 s, however it is derived); these two totals by flags.
struct ResourceLimits {
  /// Logged trajectory rows, i.e. run.duration / log.period + 1 (the log is held in memory, ≈ 8
  /// bytes per value, and written as CSV, ≤ 25 bytes per value): `--max-rows`.
  double max_rows = 1e6;
  /// Simulator steps: controller (and drive) ticks and integrator steps over the run:
  /// `--max-steps`.
  double max_steps = 2e8;
};

/// The cost of one run, estimated from its config before it starts: the duration in effect and
/// where it comes from, the logged rows and the memory and CSV they take, the ticks of the
/// fastest clock and the integrator steps it needs at least.
struct RunBudget {
  static constexpr double kMaxDuration = 1e6;        ///< [s], however derived
  static constexpr double kMaxStepsPerSecond = 1e7;  ///< integrator steps per simulated second

  double duration = 0.0;          ///< [s] the run's length (EffectiveDuration)
  std::string duration_source;    ///< "run.duration", or how it is derived ("2 pi/intention.omega")
  std::string duration_key;       ///< the key the duration comes from ("intention.omega")
  double log_period = 0.0;        ///< [s]
  double rows = 0.0;              ///< logged rows
  int columns = 0;                ///< logged values per row (an upper bound)
  double memory_bytes = 0.0;      ///< of the in-memory log
  double csv_bytes = 0.0;         ///< an upper bound of trajectory.csv
  double ticks = 0.0;             ///< events of the fastest periodic clock
  std::string fastest_clock;      ///< its key ("controller.period", "drive.current_period")
  double integrator_steps = 0.0;  ///< at least (rk4: duration/fixed_step; max_step; one per event)
  /// The most integrator steps the run may take between two events (IntegratorSettings::
  /// max_steps): kMaxStepsPerSecond × the shortest event interval, at least 1000. A run that
  /// needs more (tolerances the problem cannot meet) fails there instead of running for hours.
  long max_steps_between_events = 0;

  /// The budget of `config` run at the rig's `clocks` (its named periods, RigDefinition::Clocks:
  /// the fastest bounds the ticks) logging about `columns` values per row.
  static RunBudget Of(const diagrams::RigConfig& config,
                      const std::vector<std::pair<std::string, double>>& clocks, int columns);

  /// Refuses the run with UsageError when it exceeds `limits` or the duration limit, naming the
  /// key and its value (and, with `origin`, where it was set), the estimate, the limit and the
  /// flag or key that raises it.
  void Check(const ResourceLimits& limits,
             const std::map<std::string, std::string>& origin = {}) const;
};

}  // namespace forcesync::study
