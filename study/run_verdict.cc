#include "study/run_verdict.h"

#include <cmath>
#include <stdexcept>

#include "analysis/force_metrics.h"
#include "study/rig_definition.h"
#include "study/run_output.h"

namespace forcesync::study {

std::string_view VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kConverged:
      return "converged";
    case Verdict::kBounded:
      return "bounded";
    case Verdict::kLyapunovBroken:
      return "lyapunov_broken";
    case Verdict::kDiverged:
      return "diverged";
    case Verdict::kFailed:
      return "failed";
  }
  return "failed";
}

Verdict ParseVerdict(std::string_view name) {
  for (Verdict v : {Verdict::kConverged, Verdict::kBounded, Verdict::kLyapunovBroken,
                    Verdict::kDiverged, Verdict::kFailed})
    if (VerdictName(v) == name) return v;
  throw std::invalid_argument("verdict '" + std::string(name) +
                              "' is unknown; allowed: converged, bounded, lyapunov_broken, "
                              "diverged, failed");
}

void VerdictCriteria::Validate() const {
  auto positive = [](const char* name, double v) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(name) + " = " + Printf("%g", v) +
                                  " is out of range; allowed: > 0");
  };
  positive("converged_rms", converged_rms);
  if (!(tail >= 0) || !std::isfinite(tail))
    throw std::invalid_argument("tail = " + Printf("%g", tail) +
                                " is out of range; allowed: >= 0 s (0 = the last quarter)");
  positive("force_bound", force_bound);
  positive("state_bound", state_bound);
  positive("sync_tolerance", sync_tolerance);
}

RunAssessment AssessRun(const RigDefinition& rig, const RunResult& result,
                        const VerdictCriteria& criteria) {
  const std::string force = rig.roles().force;
  const std::string unit = result.config ? result.config->units().force : std::string("N");
  RunAssessment a;
  const systems::SimulationStatus& status = result.status;
  const bool ended_early =
      status.outcome == systems::SimulationStatus::Outcome::kNonFinite ||
      status.outcome == systems::SimulationStatus::Outcome::kIntegratorFailure ||
      status.outcome == systems::SimulationStatus::Outcome::kBlockError;
  const systems::Logger* log = result.trajectory.get();
  const int rows = log ? log->num_rows() : 0;
  if (rows > 0) {
    const int t_col = log->ColumnIndex("t");
    const int f_col = result.HasColumn(force) ? log->ColumnIndex(force) : -1;
    for (int c = 0; c < log->num_columns(); ++c) {
      if (c == t_col) continue;
      for (int r = 0; r < rows; ++r) {
        const double v = std::abs(log->at(r, c));
        if (c == f_col) {
          if (!(v <= a.max_abs_force)) a.max_abs_force = v;
        } else if (!(v <= a.max_abs_state)) {
          a.max_abs_state = v;
          a.max_state_column = log->column_names()[c];
        }
      }
    }
    const std::vector<double> t = log->Column("t"), f = result.Column(force);
    const double t_end = t.back();
    const double tail = criteria.tail > 0 ? criteria.tail : 0.25 * (t_end - t.front());
    a.tail_start = std::max(t.front(), t_end - tail);
    std::vector<double> tt, ff;
    for (size_t i = 0; i < t.size() && i < f.size(); ++i)
      if (t[i] >= a.tail_start) {
        tt.push_back(t[i]);
        ff.push_back(f[i]);
      }
    a.tail_rms = ff.empty() ? 0.0 : analysis::Rms(tt, ff);
  }
  if (status.outcome == systems::SimulationStatus::Outcome::kOutOfMemory ||
      status.outcome == systems::SimulationStatus::Outcome::kInterrupted) {
    // Not the loop's doing: the run was not carried out, so it says nothing about stability.
    a.verdict = Verdict::kFailed;
    a.reason = std::string(OutcomeName(status.outcome)) + Printf(" at t = %g s", status.time);
    return a;
  }
  if (ended_early) {
    a.verdict = Verdict::kDiverged;
    a.reason = std::string(OutcomeName(status.outcome)) + Printf(" at t = %g s", status.time);
    return a;
  }
  if (!(a.max_abs_force <= criteria.force_bound)) {
    a.verdict = Verdict::kDiverged;
    a.reason = Printf("max |f| = %.4g %s > force_bound %g %s", a.max_abs_force, unit.c_str(),
                      criteria.force_bound, unit.c_str());
    return a;
  }
  if (!(a.max_abs_state <= criteria.state_bound)) {
    a.verdict = Verdict::kDiverged;
    a.reason = Printf("max |%s| = %.4g > state_bound %g", a.max_state_column.c_str(),
                      a.max_abs_state, criteria.state_bound);
    return a;
  }
  if (status.outcome == systems::SimulationStatus::Outcome::kStoppedByMonitor) {
    a.verdict = Verdict::kLyapunovBroken;
    a.reason = Printf("stopped by a monitor at t = %g s: ", status.time) + status.message;
    return a;
  }
  if (result.theorem1.checked && !result.theorem1.l2_bound_holds) {
    a.verdict = Verdict::kLyapunovBroken;
    a.reason = Printf("Theorem 1: int f^2 dt = %.4g > k_h V1(0) = %.4g",
                      result.theorem1.force_l2_squared, result.theorem1.l2_bound);
    return a;
  }
  if (a.tail_rms < criteria.converged_rms) {
    a.verdict = Verdict::kConverged;
    a.reason = Printf("tail RMS f = %.4g %s < %g %s", a.tail_rms, unit.c_str(),
                      criteria.converged_rms, unit.c_str());
  } else {
    a.verdict = Verdict::kBounded;
    a.reason = Printf("tail RMS f = %.4g %s >= %g %s", a.tail_rms, unit.c_str(),
                      criteria.converged_rms, unit.c_str());
  }
  return a;
}

}  // namespace forcesync::study
