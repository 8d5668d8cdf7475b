#pragma once

#include <string>
#include <string_view>

#include "study/run_result.h"

namespace forcesync::study {

class RigDefinition;

/// The verdict on one run of a sweep, in increasing severity (a stability-map cell that holds
/// several runs shows the most severe).
enum class Verdict {
  kConverged,       ///< tail RMS of f below VerdictCriteria::converged_rms
  kBounded,         ///< not converged, but nothing grew past the bounds and the run finished
  kLyapunovBroken,  ///< bounded or converged, but a checked Lyapunov statement failed (see below)
  kDiverged,        ///< non-finite, integrator failure, a block error, or a bound exceeded
  kFailed,          ///< the run could not be carried out at all (an exception while building it)
};

/// "converged", "bounded", "lyapunov_broken", "diverged", "failed".
std::string_view VerdictName(Verdict verdict);
/// The inverse of VerdictName; throws std::invalid_argument listing the names.
Verdict ParseVerdict(std::string_view name);

/// The thresholds of a verdict (the `criteria:` section of a sweep file). Units SI.
struct VerdictCriteria {
  /// [N] > 0: converged when the RMS of f over the tail is below it. The paper's settling
  /// threshold (docs/equations.md §8) is 0.1 N.
  double converged_rms = 0.1;
  /// [s] ≥ 0: the tail is the last `tail` seconds of the run; 0 = the last quarter of it.
  double tail = 0.0;
  /// [N] > 0: diverged when |f| exceeds it anywhere (the paper's runs stay below 6 N).
  double force_bound = 1e3;
  /// > 0, in each logged column's unit (m, rad, rad/s, the estimates): diverged when any logged
  /// signal other than t and f exceeds it (a diverging learning run reaches joint errors of
  /// ~1e4 rad before the integrator gives up).
  double state_bound = 1e3;
  /// [m] > 0: the band |x − x_h| of the time to synchronise (analysis::HumanEffortOptions).
  double sync_tolerance = 0.005;

  /// Throws std::invalid_argument naming the first criterion out of range.
  void Validate() const;
};

/// A run's verdict with the figures it rests on.
struct RunAssessment {
  Verdict verdict = Verdict::kFailed;
  std::string reason;          ///< one line, e.g. "|f| = 1.2e3 N > force_bound 1e3 N at t = 3.1 s"
  double tail_rms = 0.0;       ///< [N]
  double tail_start = 0.0;     ///< [s]
  double max_abs_force = 0.0;  ///< [N]
  double max_abs_state = 0.0;  ///< largest |v| over the logged columns other than t and f
  std::string max_state_column;
};

/// The rules, in order:
/// 0. failed: the run was interrupted or ran out of memory (SimulationStatus kInterrupted,
///    kOutOfMemory) — it was not carried out, so it says nothing about the loop;
/// 1. diverged: the run ended early with a non-finite value, an integrator failure or a block
///    error (a diverging arm leaves the inverse kinematics' workspace), or |f| > force_bound, or a
///    logged signal > state_bound;
/// 2. lyapunov_broken: a Lyapunov check ran along the run and its integral statement failed —
///    today Theorem 1's L2 budget ∫ f² dt ≤ k_h V1(0) (RunResult::theorem1, adaptive
///    point-to-point). The pointwise decrease (28) is not used: on the sampled loop it is broken at
///    almost every tick by the tracking-error term of Lemma 2 (docs/equations.md §5), so it would
///    flag every run; its violation count and worst margin are in the table instead. A run a
///    monitor stopped (SimulationStatus kStoppedByMonitor) also counts here.
/// 3. converged: tail RMS of f < converged_rms;
/// 4. bounded otherwise.
/// A run with fewer than two logged rows is diverged if it ended early, else assessed on what
/// exists.
/// The force is the rig's interaction force column (TrajectoryRoles::force), in its unit.
RunAssessment AssessRun(const RigDefinition& rig, const RunResult& result,
                        const VerdictCriteria& criteria);

}  // namespace forcesync::study
