#include "study/stability_json.h"

#include <cmath>

#include "analysis/json_summary.h"
#include "study/report_text.h"
#include "study/run_output.h"

namespace forcesync::study {
namespace {

using analysis::FiniteJson;

nlohmann::json InequalityJson(const diagrams::StabilityReport::Inequality& in,
                              const std::string& basis) {
  nlohmann::json j;
  j["name"] = in.name;
  j["basis"] = basis;
  j["equation"] = in.equation;
  j["reading"] = in.reading;
  j["form"] = in.form;
  j["statement"] = in.statement;
  j["c"] = FiniteJson(in.c);
  j["start_time"] = FiniteJson(in.start_time);
  j["V_initial"] = FiniteJson(in.v_initial);
  j["V_final"] = FiniteJson(in.v_final);
  j["intervals"] = in.intervals;
  j["violations"] = in.violations;
  j["holds"] = in.holds();
  j["worst_margin"] = FiniteJson(in.worst_margin);
  j["worst_interval"] = {FiniteJson(in.worst_t_begin), FiniteJson(in.worst_t_end)};
  j["worst_V"] = {FiniteJson(in.worst_v_begin), FiniteJson(in.worst_v_end)};
  j["worst_supply"] = FiniteJson(in.worst_supply);
  j["first_violation_time"] = FiniteJson(in.first_violation_time);
  j["summed_excess"] = FiniteJson(in.summed_excess);
  j["required_decrease"] = FiniteJson(in.required_decrease);
  j["relative_excess"] =
      in.required_decrease > 0 ? FiniteJson(in.summed_excess / in.required_decrease) : nullptr;
  j["cumulative_margin"] = FiniteJson(in.cumulative_margin);
  j["worst_cumulative_margin"] = FiniteJson(in.worst_cumulative_margin);
  j["worst_cumulative_time"] = FiniteJson(in.worst_cumulative_time);
  j["cumulative_holds"] = in.cumulative_holds();
  return j;
}

}  // namespace

nlohmann::json StabilityJson(const diagrams::StabilityReport& r) {
  nlohmann::json j;
  j["theorem"] = r.theorem;
  j["lyapunov_function"] = r.lyapunov_function;
  j["c_h_law"] = r.c_h_law;
  j["gamma_reading"] = r.gamma_reading;
  j["robust_variants"] = r.robust_variants;
  j["signals"] = r.signals;
  j["measured_basis"] = r.measured_basis;
  j["model_basis"] = r.model_basis;
  if (!r.basis_note.empty()) j["basis_note"] = r.basis_note;
  if (!r.not_checked.empty()) j["not_checked"] = r.not_checked;
  j["tick"] = FiniteJson(r.tick);
  j["ticks"] = r.ticks;
  nlohmann::json inequalities = nlohmann::json::array();
  for (const auto& in : r.inequalities) inequalities.push_back(InequalityJson(in, r.model_basis));
  j["inequalities"] = inequalities;
  nlohmann::json budgets = nlohmann::json::array();
  for (const auto& b : r.l2_budgets)
    budgets.push_back({{"reading", b.reading},
                       {"basis", r.model_basis},
                       {"statement", "int f^2 dt <= V(t_0)/c"},
                       {"int_f_squared", FiniteJson(b.integral)},
                       {"bound", FiniteJson(b.bound)},
                       {"holds", b.holds()}});
  j["l2_budget"] = budgets;
  j["lemma2_error"] = {{"definition",
                        "e = x - x_d (the position along the interaction axis minus the outer "
                        "loop's command: the arm's tip x, the wrist's angle)"},
                       {"basis", r.measured_basis},
                       {"int_e_squared", FiniteJson(r.e_l2_squared)},
                       {"rms", FiniteJson(r.e_rms)},
                       {"tail_rms", FiniteJson(r.e_tail_rms)},
                       {"max", FiniteJson(r.e_max)},
                       {"decays", r.e_decays}};
  j["states"] = {{"basis", r.measured_basis},
                 {"max_abs", FiniteJson(r.max_abs_state)},
                 {"name", r.max_state_name},
                 {"bound", FiniteJson(r.state_bound)},
                 {"bounded", r.states_bounded}};
  j["force_convergence"] = {{"basis", r.measured_basis},
                            {"tail_rms", FiniteJson(r.f_tail_rms)},
                            {"tail_start", FiniteJson(r.f_tail_start)},
                            {"threshold", FiniteJson(r.converged_rms)},
                            {"converges", r.f_converges}};
  if (r.theorem == "Theorem 3" || r.fit.fitted) {
    j["network_fit"] = {{"basis", r.model_basis},
                        {"fitted", r.fit.fitted},
                        {"weights", r.fit.weights},
                        {"samples", r.fit.samples},
                        {"residual_rms", FiniteJson(r.fit.residual_rms)},
                        {"residual_max", FiniteJson(r.fit.residual_max)},
                        {"target_rms", FiniteJson(r.fit.target_rms)},
                        {"epsilon", FiniteJson(r.fit.epsilon)},
                        {"epsilon_dominates", r.fit.epsilon_dominates()},
                        {"ideal_weights", r.fit.ideal_weights}};
  }
  if (!r.estimate_final.empty())
    j["estimates"] = {{"basis", r.measured_basis},
                      {"names", {"x_h_hat", "c_h_hat", "k1_hat", "k2_hat"}},
                      {"initial", r.estimate_initial},
                      {"final", r.estimate_final}};
  j["stopped"] = r.stopped;
  if (r.stopped) j["stop_reason"] = r.stop_reason;
  return j;
}

void AddStabilityJson(const diagrams::StabilityReport& report, nlohmann::json* j) {
  if (report.checked) (*j)["stability"]["lyapunov"] = StabilityJson(report);
}

std::vector<std::string> StabilityLines(const diagrams::StabilityReport& r) {
  std::vector<std::string> lines;
  if (!r.checked) return lines;
  const bool robot = r.model_basis != r.measured_basis;
  const auto tag = [robot](const std::string& basis) { return robot ? " [" + basis + "]" : ""; };
  if (!r.not_checked.empty()) lines.push_back("Lyapunov monitors: no V watched: " + r.not_checked);
  if (!r.theorem.empty())
    lines.push_back("Lyapunov monitors: " + r.theorem + ", " + r.lyapunov_function + " (c_h law " +
                    r.c_h_law + ", gamma " + r.gamma_reading + "), " + std::to_string(r.ticks) +
                    " ticks");
  for (const auto& in : r.inequalities)
    lines.push_back("  " + in.name + tag(r.model_basis) + ": " +
                    Printf("broken on %ld of %ld intervals", in.violations, in.intervals) +
                    ", worst margin " + ReportNumber(in.worst_margin, "%.3g") +
                    ", integrated form " + (in.cumulative_holds() ? "holds" : "broken"));
  for (const auto& b : r.l2_budgets)
    lines.push_back("  L2 budget, " + b.reading + " reading" + tag(r.model_basis) +
                    ": int f^2 dt = " + ReportNumber(b.integral) + " <= V(t_0)/c = " +
                    ReportNumber(b.bound) + ": " + (b.holds() ? "holds" : "broken"));
  lines.push_back("  Lemma 2's error e = x - x_d" + tag(r.measured_basis) + ": int e^2 dt = " +
                  ReportNumber(r.e_l2_squared) + ", RMS " + ReportNumber(r.e_rms) + ", tail RMS " +
                  ReportNumber(r.e_tail_rms) + ": " + (r.e_decays ? "decays" : "does not decay"));
  lines.push_back("  f -> 0" + tag(r.measured_basis) + ": tail RMS " + ReportNumber(r.f_tail_rms) +
                  " (threshold " + ReportNumber(r.converged_rms) +
                  "): " + (r.f_converges ? "converges" : "does not converge"));
  lines.push_back(
      "  states" + tag(r.measured_basis) + ": max |x| = " + ReportNumber(r.max_abs_state) +
      (r.max_state_name.empty() ? "" : " (" + r.max_state_name + ")") + " against " +
      ReportNumber(r.state_bound) + ": " + (r.states_bounded ? "bounded" : "not bounded"));
  if (!r.estimate_final.empty())
    lines.push_back("  estimates [x_h, c_h, k1, k2]_hat" + tag(r.measured_basis) + ": " +
                    ReportList(r.estimate_initial, "%.4g") + " -> " +
                    ReportList(r.estimate_final, "%.4g"));
  if (!r.basis_note.empty()) lines.push_back("  basis: " + r.basis_note);
  return lines;
}

std::vector<std::pair<analysis::GnuplotPlot, std::string>> StabilityPlots(
    const diagrams::StabilityReport& r, const std::string& title) {
  std::vector<std::pair<analysis::GnuplotPlot, std::string>> out;
  if (!r.checked || r.inequalities.empty()) return out;
  analysis::GnuplotPlot plot(title + ": " + r.theorem + ", V(t) against its bounds (c_h law " +
                             r.c_h_law +
                             (r.model_basis == "model" ? "; V from the model's human)" : ")"));
  bool first = true;
  for (const char* reading : {"corrected", "paper"}) {
    const auto* plain = r.Find(reading, "plain");
    const auto* lemma = r.Find(reading, "lemma2");
    if (plain == nullptr || lemma == nullptr || plain->t.size() < 2) continue;
    auto& panel = first ? plot.panel() : plot.AddPanel();
    first = false;
    panel
        .SetTitle(std::string(reading) + " reading (true k-parameters " +
                  (std::string(reading) == "corrected" ? "-k1/k_h, -k2/k_h)" : "+k1/k_h, +k2/k_h)"))
        .SetXLabel("t [s]")
        .SetYLabel("V")
        .AddSeries("V(t)", plain->t, plain->v)
        .AddSeries("V(t0) - c int f^2 " + plain->equation, plain->t, plain->bound,
                   analysis::GnuplotPlot::Style::kDashed)
        .AddSeries("V(t0) + int (-c f^2 + e f) (Lemma 2)", lemma->t, lemma->bound,
                   analysis::GnuplotPlot::Style::kDashed);
  }
  if (!first) out.emplace_back(std::move(plot), "lyapunov.png");
  return out;
}

}  // namespace forcesync::study
