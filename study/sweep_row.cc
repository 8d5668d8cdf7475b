#include "study/sweep_row.h"

#include <charconv>
#include <cmath>

#include "analysis/human_effort_metrics.h"
#include "study/rig_definition.h"
#include "study/run_output.h"
#include "study/run_verdict.h"

namespace forcesync::study {
namespace {

/// The result columns every rig has, before the rig's metrics and the message.
const std::vector<std::string>& ResultColumns() {
  static const std::vector<std::string> c = {"verdict",
                                             "reason",
                                             "outcome",
                                             "t_end",
                                             "f_initial",
                                             "f_final",
                                             "f_rms",
                                             "f_peak",
                                             "f_tail_rms",
                                             "f_l2",
                                             "time_below",
                                             "max_abs_estimate",
                                             "max_abs_state",
                                             "final_position",
                                             "interaction_work",
                                             "tracking_rms",
                                             "tracking_peak",
                                             "time_to_synchronise",
                                             "lyapunov_checked",
                                             "lyapunov_violations",
                                             "lyapunov_worst_margin",
                                             "lyapunov_l2",
                                             "lyapunov_l2_bound",
                                             "steps",
                                             "rhs_evaluations"};
  return c;
}

/// Every result column of the plan's rig: ResultColumns(), its metrics, message.
std::vector<std::string> AllResultColumns(const SweepPlan& plan) {
  std::vector<std::string> c = ResultColumns();
  for (const MetricDefinition& m : plan.rig().Metrics()) c.push_back(m.key);
  c.push_back("message");
  return c;
}

std::string OneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  return s;
}

void AppendCsvField(const std::string& f, std::string* out) {
  if (f.find_first_of(",\"\n\r") == std::string::npos) {
    *out += f;
    return;
  }
  *out += '"';
  for (char c : f) {
    if (c == '"') *out += '"';
    *out += c;
  }
  *out += '"';
}

}  // namespace

std::string NumberText(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, ptr);
}

std::string SweepRow::CsvLine() const {
  std::string out;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i) out += ',';
    AppendCsvField(fields[i], &out);
  }
  return out;
}

bool SweepRow::ParseCsvLine(const std::string& line, size_t columns, SweepRow* row) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          fields.back() += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n' || c == '\r') {
      return false;
    } else {
      fields.back() += c;
    }
  }
  if (quoted || fields.size() != columns) return false;
  long index = -1;
  const std::string& f = fields[0];
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), index);
  if (ec != std::errc() || ptr != f.data() + f.size() || index < 0) return false;
  row->index = index;
  row->fields = std::move(fields);
  return true;
}

std::vector<std::string> SweepColumns(const SweepPlan& plan) {
  std::vector<std::string> c = {"index"};
  c.insert(c.end(), plan.varied_keys().begin(), plan.varied_keys().end());
  const std::vector<std::string> results = AllResultColumns(plan);
  c.insert(c.end(), results.begin(), results.end());
  return c;
}

size_t VerdictColumn(const SweepPlan& plan) { return 1 + plan.varied_keys().size(); }

SweepRow MakeSweepRow(const SweepPlan& plan, long index, const RunResult& r) {
  const VerdictCriteria& criteria = plan.spec().criteria;
  const RigDefinition& rig = plan.rig();
  const TrajectoryRoles roles = rig.roles();
  const RunAssessment a = AssessRun(rig, r, criteria);
  analysis::HumanEffortMetrics effort;
  const systems::Logger* log = r.trajectory.get();
  double t_end = r.status.time;
  if (log && log->num_rows() >= 2) {
    t_end = log->at(log->num_rows() - 1, 0);
    const std::vector<double> t = r.Column("t"), x = r.Column(roles.position),
                              xh = r.Column(roles.intention), f = r.Column(roles.force),
                              xdot = rig.InteractionVelocity(r);
    analysis::HumanEffortOptions options;
    options.sync_tolerance = criteria.sync_tolerance;
    if (!xh.empty() && xdot.size() == t.size())
      effort = analysis::ComputeHumanEffortMetrics(t, x, xdot, xh, f, options);
  }
  SweepRow row;
  row.index = index;
  row.fields.push_back(std::to_string(index));
  for (const std::string& v : plan.Values(index)) row.fields.push_back(v);
  const analysis::ForceMetrics& m = r.force;
  const Theorem1Check& th = r.theorem1;
  for (const std::string& v : {std::string(VerdictName(a.verdict)),
                               OneLine(a.reason),
                               std::string(OutcomeName(r.status.outcome)),
                               NumberText(t_end),
                               NumberText(m.initial_value),
                               NumberText(m.final_value),
                               NumberText(m.rms),
                               NumberText(m.peak_abs),
                               NumberText(a.tail_rms),
                               NumberText(m.l2_norm),
                               NumberText(m.time_below),
                               NumberText(r.max_abs_estimate),
                               NumberText(a.max_abs_state),
                               NumberText(r.final_position),
                               NumberText(effort.interaction_work),
                               NumberText(effort.tracking_rms),
                               NumberText(effort.tracking_peak),
                               NumberText(effort.time_to_synchronise),
                               std::string(th.checked ? "1" : "0"),
                               std::to_string(th.violations),
                               NumberText(th.worst_margin),
                               NumberText(th.force_l2_squared),
                               NumberText(th.l2_bound),
                               std::to_string(r.stats.steps),
                               std::to_string(r.stats.rhs_evaluations)})
    row.fields.push_back(v);
  for (const MetricDefinition& metric : rig.Metrics())
    row.fields.push_back(NumberText(r.Metric(metric.key)));
  row.fields.push_back(OneLine(r.status.message));
  return row;
}

SweepRow MakeFailedRow(const SweepPlan& plan, long index, const std::string& message) {
  SweepRow row;
  row.index = index;
  row.fields.push_back(std::to_string(index));
  for (const std::string& v : plan.Values(index)) row.fields.push_back(v);
  const size_t results = AllResultColumns(plan).size();
  for (size_t i = 0; i < results; ++i) row.fields.push_back("");
  const size_t base = 1 + plan.varied_keys().size();
  row.fields[base] = std::string(VerdictName(Verdict::kFailed));
  row.fields[base + 1] = "the run could not be carried out";
  row.fields[base + results - 1] = OneLine(message);
  return row;
}

}  // namespace forcesync::study
