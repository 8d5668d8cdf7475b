#pragma once

#include <string>
#include <vector>

#include "study/run_result.h"
#include "study/sweep_plan.h"

namespace forcesync::study {

/// One run's line of a sweep table: every field as text, in the order of SweepColumns(plan).
/// Numbers are written in the shortest form that reads back to the same double ("inf", "nan"
/// for non-finite), so a row is the same bytes whichever process computed it, and the table
/// re-read from a journal is the table that was computed.
///
/// Columns: index, the varied keys (grid, then Monte Carlo), verdict, reason, outcome, t_end [s],
/// f_initial, f_final, f_rms, f_peak, f_tail_rms, f_l2 [force unit s^½], time_below [s] (|f| below
/// metrics.threshold for good), max_abs_estimate, max_abs_state, final_position,
/// interaction_work [J], tracking_rms, tracking_peak, time_to_synchronise [s], lyapunov_checked
/// (0/1), lyapunov_violations, lyapunov_worst_margin, lyapunov_l2, lyapunov_l2_bound, steps,
/// rhs_evaluations, the rig's metrics (RigDefinition::Metrics: the arm's max_joint_error, the
/// wrist's max_tracking_error, max_abs_current), message (the run's status message). Units are
/// the rig's (force in N or N m, position in m or rad).
/// f_rms and f_peak are also the human-effort RMS and peak force. No wall time: it differs
/// between runs of the same sweep (it is in run_info.json).
struct SweepRow {
  long index = 0;
  std::vector<std::string> fields;  ///< fields[0] is the index

  /// RFC 4180 CSV, no line end.
  std::string CsvLine() const;
  /// Parses CsvLine()'s output; false if it does not have `columns` fields or the index is bad.
  static bool ParseCsvLine(const std::string& line, size_t columns, SweepRow* row);
};

/// The column names of a plan's table.
std::vector<std::string> SweepColumns(const SweepPlan& plan);
/// Index of the `verdict` column (after index and the varied keys).
size_t VerdictColumn(const SweepPlan& plan);

/// The row of run `index` from its result.
SweepRow MakeSweepRow(const SweepPlan& plan, long index, const RunResult& result);
/// The row of a run that could not be carried out (verdict "failed", `message` the exception).
SweepRow MakeFailedRow(const SweepPlan& plan, long index, const std::string& message);

/// The shortest text that reads back to `v` ("inf", "-inf", "nan" for non-finite).
std::string NumberText(double v);

}  // namespace forcesync::study
