#include "diagrams/paper_case.h"

#include <algorithm>
#include <cmath>

#include "diagrams/paper_loop.h"
#include "diagrams/progress_callback.h"
#include "diagrams/stability_monitors.h"
#include "systems/simulation/simulator.h"

namespace forcesync::diagrams {
namespace {

double MaxAbsOfColumns(const systems::Logger& log, const std::vector<std::string>& names) {
  double worst = 0.0;
  for (int c = 1; c < log.num_columns(); ++c) {
    const std::string& name = log.column_names()[c];
    const bool wanted = std::any_of(names.begin(), names.end(), [&](const std::string& prefix) {
      return name.rfind(prefix, 0) == 0;
    });
    if (!wanted) continue;
    for (int r = 0; r < log.num_rows(); ++r) {
      const double v = std::abs(log.at(r, c));
      if (!(v <= worst)) worst = v;  // a NaN wins, so it shows in the summary
    }
  }
  return worst;
}

}  // namespace

Theorem1Check Theorem1CheckOf(const StabilityReport& report) {
  Theorem1Check check;
  const StabilityReport::Inequality* plain = report.Find("paper", "plain");
  if (report.theorem != "Theorem 1" || plain == nullptr) return check;
  check.checked = true;
  check.v_initial = plain->v_initial;
  check.v_final = plain->v_final;
  check.violations = plain->violations;
  check.worst_margin = plain->worst_cumulative_margin;
  for (const StabilityReport::L2Budget& budget : report.l2_budgets) {
    if (budget.reading != "paper") continue;
    check.force_l2_squared = budget.integral;
    check.l2_bound = budget.bound;
    check.l2_bound_holds = budget.holds();
  }
  return check;
}

PaperCaseResult RunPaperCase(const PaperLoopConfig& config, const ProgressCallback& progress,
                             const std::atomic<bool>* stop) {
  PaperLoop loop = BuildPaperLoop(config);
  PaperCaseResult result;
  result.config = config;
  result.trajectory = std::make_unique<systems::Logger>(config.log_period);
  loop.AddTrajectoryColumns(result.trajectory.get());

  systems::SimulatorConfig sim_config;
  sim_config.integrator = config.integrator;
  sim_config.settings = config.settings;
  sim_config.stop_request = stop;
  systems::Simulator simulator(*loop.diagram, sim_config);
  simulator.AddLogger(result.trajectory.get());
  const double t_final = config.EffectiveDuration();
  if (progress) simulator.AddMonitor(ProgressMonitor(progress, t_final));
  // Theorem 1 is watched on every adaptive point-to-point run (PaperCaseResult::theorem1, in
  // summary.json's stability.theorem1) by the same monitors as monitor.lyapunov; their whole
  // report is kept only when monitor.lyapunov asks for it, and only monitor.lyapunov may stop a
  // run (monitor.stop).
  const bool theorem1 = config.scenario == Scenario::kPointToPoint &&
                        config.controller == Controller::kAdaptive && !config.estimator_factory &&
                        loop.estimate.valid();
  std::unique_ptr<StabilityMonitors> stability = MakeStabilityMonitors(loop);
  if (!stability && theorem1) {
    PaperLoopConfig watch = loop.config;
    watch.stability.monitors.stop = false;
    stability = std::make_unique<StabilityMonitors>(*loop.diagram, StabilitySignalsOf(loop), watch);
  }
  if (stability) stability->AttachTo(simulator, t_final);  // docs/stability_analysis.md
  result.status = simulator.AdvanceTo(t_final);
  result.stats = simulator.stats();
  if (stability) {
    StabilityReport report = stability->Report();
    if (theorem1) result.theorem1 = Theorem1CheckOf(report);
    if (config.stability.monitors.lyapunov) result.stability = std::move(report);
  }

  const systems::Logger& log = *result.trajectory;
  if (log.num_rows() > 0) {
    analysis::MetricsOptions options;
    options.threshold = 0.1;
    options.period =
        config.scenario == Scenario::kPeriodic ? config.EffectiveLearningPeriod() : t_final;
    if (log.num_rows() >= 2) {
      result.force = analysis::ComputeForceMetrics(log.Column("t"), log.Column("f"), options);
    } else {
      result.force.initial_value = result.force.final_value = log.at(0, log.ColumnIndex("f"));
    }
    result.max_joint_error = MaxAbsOfColumns(log, {"e1", "e2"});
    result.max_abs_estimate =
        MaxAbsOfColumns(log, {"xh_hat", "ch_hat", "k1_hat", "k2_hat", "upsilon"});
    result.final_x = log.at(log.num_rows() - 1, log.ColumnIndex("x"));
  }
  return result;
}

}  // namespace forcesync::diagrams
