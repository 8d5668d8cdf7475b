#include "study/run_budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "config/value_text.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

using config::FormatNumber;

/// "1.2 GB", "35 MB", "800 kB".
std::string Bytes(double b) {
  char buffer[32];
  if (b >= 1e9)
    std::snprintf(buffer, sizeof buffer, "%.3g GB", b / 1e9);
  else if (b >= 1e6)
    std::snprintf(buffer, sizeof buffer, "%.3g MB", b / 1e6);
  else
    std::snprintf(buffer, sizeof buffer, "%.3g kB", b / 1e3);
  return buffer;
}

std::string Count(double n) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", n);
  return buffer;
}

std::string SetBy(const std::map<std::string, std::string>& origin, const std::string& key) {
  const auto it = origin.find(key);
  return it == origin.end() ? " (default)" : " (set by " + it->second + ")";
}

}  // namespace

RunBudget RunBudget::Of(const diagrams::RigConfig& c,
                        const std::vector<std::pair<std::string, double>>& clocks, int columns) {
  RunBudget b;
  b.duration = c.EffectiveDuration();
  b.duration_source = c.DurationSource();
  b.duration_key = c.DurationKey();
  b.log_period = c.loop.log_period;
  b.rows = std::floor(b.duration / c.loop.log_period) + 1.0;
  if (!std::isfinite(b.rows)) b.rows = HUGE_VAL;
  b.columns = columns;
  b.memory_bytes = b.rows * columns * 8.0;
  b.csv_bytes = b.rows * columns * 25.0;
  // The fastest clock bounds the events per simulated second.
  double fastest = c.loop.controller_period;
  b.fastest_clock = "controller.period";
  for (const auto& [key, period] : clocks)
    if (period < fastest) {
      fastest = period;
      b.fastest_clock = key;
    }
  b.ticks = b.duration / fastest;
  double steps = b.ticks;  // at least one step per event interval
  if (c.loop.integrator == systems::IntegratorKind::kRk4)
    steps = std::max(steps, b.duration / c.loop.settings.fixed_step);
  else if (std::isfinite(c.loop.settings.max_step))
    steps = std::max(steps, b.duration / c.loop.settings.max_step);
  b.integrator_steps = steps;
  const double per_interval = kMaxStepsPerSecond * fastest;
  b.max_steps_between_events = static_cast<long>(std::clamp(std::ceil(per_interval), 1000.0, 1e9));
  return b;
}

void RunBudget::Check(const ResourceLimits& limits,
                      const std::map<std::string, std::string>& origin) const {
  if (!(duration <= kMaxDuration)) {
    const std::string source = duration_source + SetBy(origin, duration_key);
    throw UsageError("run.duration = " + FormatNumber(duration) + " s (" + source +
                     ") exceeds the limit of " + FormatNumber(kMaxDuration) +
                     " s; set run.duration explicitly (at most " + FormatNumber(kMaxDuration) +
                     " s)");
  }
  if (!(rows <= limits.max_rows))
    throw UsageError("log.period = " + FormatNumber(log_period) + " s" +
                     SetBy(origin, "log.period") + " logs " + Count(rows) +
                     " rows over run.duration = " + FormatNumber(duration) + " s (≈ " +
                     Bytes(memory_bytes) + " of memory, up to " + Bytes(csv_bytes) +
                     " of trajectory.csv); the limit is " + Count(limits.max_rows) +
                     " rows: raise it with --max-rows, or set a larger log.period or a shorter "
                     "run.duration");
  const double steps = std::max(ticks, integrator_steps);
  if (!(steps <= limits.max_steps)) {
    const bool by_integrator = integrator_steps > ticks;
    const std::string why =
        by_integrator ? "integrator steps of at most integrator.fixed_step or integrator.max_step"
                      : "ticks of " + fastest_clock + SetBy(origin, fastest_clock);
    throw UsageError("the run needs ≈ " + Count(steps) + " simulator steps (" + why +
                     " over run.duration = " + FormatNumber(duration) + " s); the limit is " +
                     Count(limits.max_steps) +
                     ": raise it with --max-steps, or shorten run.duration");
  }
}

}  // namespace forcesync::study
