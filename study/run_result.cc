#include "study/run_result.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace forcesync::study {

Theorem1Check Theorem1CheckOf(const diagrams::StabilityReport& report) {
  Theorem1Check check;
  const diagrams::StabilityReport::Inequality* plain = report.Find("paper", "plain");
  if (report.theorem != "Theorem 1" || plain == nullptr) return check;
  check.checked = true;
  check.v_initial = plain->v_initial;
  check.v_final = plain->v_final;
  check.violations = plain->violations;
  check.worst_margin = plain->worst_cumulative_margin;
  for (const diagrams::StabilityReport::L2Budget& budget : report.l2_budgets) {
    if (budget.reading != "paper") continue;
    check.force_l2_squared = budget.integral;
    check.l2_bound = budget.bound;
    check.l2_bound_holds = budget.holds();
  }
  return check;
}

double RunResult::Metric(std::string_view key) const {
  for (const RunMetric& m : metrics)
    if (m.key == key) return m.value;
  return std::numeric_limits<double>::quiet_NaN();
}

double RunResult::MaxAbsOfColumns(const std::vector<std::string>& names) const {
  double worst = 0.0;
  for (const std::string& name : names)
    for (double v : Column(name))
      if (!(std::abs(v) <= worst)) worst = std::abs(v);
  return worst;
}

double RunResult::MaxAbsDifference(const std::string& a, const std::string& b) const {
  const std::vector<double> x = Column(a), y = Column(b);
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
    if (!(std::abs(x[i] - y[i]) <= worst)) worst = std::abs(x[i] - y[i]);
  return worst;
}

bool RunResult::HasColumn(const std::string& name) const {
  if (!trajectory || name.empty()) return false;
  const auto& names = trajectory->column_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<double> RunResult::Column(const std::string& name) const {
  if (!HasColumn(name)) return {};
  return trajectory->Column(name);
}

}  // namespace forcesync::study
