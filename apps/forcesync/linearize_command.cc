#include "apps/forcesync/linearize_command.h"

#include <cstdio>
#include <memory>

#include "analysis/json_summary.h"
#include "apps/forcesync/cli_common.h"
#include "config/renamed_keys.h"
#include "study/config_loader.h"
#include "study/linearization_plan.h"
#include "study/loop_linearization.h"
#include "study/rig_definition.h"
#include "study/run_output.h"
#include "study/stability_boundary_search.h"

namespace forcesync::cli {
namespace {

struct LinearizeOptions {
  std::string rig = "arm", plant, integrator, config_file, out, about = "auto", boundary_key;
  std::vector<std::string> sets;
  double settle = 0.0, from = 0.0, to = 0.0, tolerance = 1e-3;
  int max_states = 400, modes = 8;
  bool linear = false, own_point = false, matrix = false, quiet = false;
  RunCheckFlags checks;
  /// Whether --boundary, --from, --to were given (an empty --boundary is refused, not ignored).
  CLI::Option *boundary_given = nullptr, *from_given = nullptr, *to_given = nullptr;
};

int Run(const LinearizeOptions& o, const std::vector<std::string>& command_line) {
  auto info = [&](const std::string& line) {
    if (!o.quiet) std::fprintf(stderr, "%s\n", line.c_str());
  };
  study::LinearizationPlan plan;
  try {
    const study::RigDefinition& rig = study::RigRegistry::Global().Get(o.rig);
    study::LinearizationRequest request;
    request.config.config_file = o.config_file;
    if (!o.plant.empty()) request.config.flags.push_back({"--plant", "arm.backend", o.plant});
    request.config.sets = o.sets;
    request.integrator = o.integrator;
    request.about = o.about;
    request.settle = o.settle;
    request.max_states = o.max_states;
    request.modes = o.modes;
    if (o.boundary_given->count() > 0) request.boundary = o.boundary_key;
    if (o.from_given->count() > 0) request.from = o.from;
    if (o.to_given->count() > 0) request.to = o.to;
    request.tolerance = o.tolerance;
    request.linear = o.linear;
    request.own_point = o.own_point;
    request.limits.max_rows = o.checks.max_rows;
    request.limits.max_steps = o.checks.max_steps;
    request.out = o.out;
    plan = study::PlanLinearization(rig, request);
    PrintWarnings(plan.warnings);
  } catch (const study::UsageError& e) {
    PrintError(std::string("linearize: ") + e.what());
    return kExitUsage;
  }
  const study::RigDefinition* rig = plan.rig;
  const diagrams::RigConfig* config = plan.config.get();
  const study::LinearizationOptions& options = plan.options;
  nlohmann::json out;
  try {
    const study::LoopLinearization l = study::LinearizeLoop(*rig, *config, options);
    info(study::Printf("linearize: %s, %s, %s at t0 = %g s, span %g s (%ld ticks), %ld states",
                       std::string(rig->name()).c_str(), study::RunLabel(*config).c_str(),
                       study::OperatingPointName(l.kind).c_str(), l.t0, l.span, l.ticks,
                       static_cast<long>(l.map.x0.size())));
    info(study::Printf(
        "linearize: spectral radius %.9f, transversal %.9f (%s), %d neutral; "
        "fixed-point distance %.3g",
        l.modes.spectral_radius, l.modes.transversal_radius, l.stable() ? "stable" : "UNSTABLE",
        l.modes.neutral_count, l.fixed_point_distance));
    int shown = 0;
    for (const analysis::Mode& m : l.modes.modes) {
      if (m.neutral || shown >= o.modes) continue;
      ++shown;
      std::string states;
      for (const auto& [name, share] : m.dominant_states)
        states += study::Printf("%s%s %.2f", states.empty() ? "" : ", ", name.c_str(), share);
      info(study::Printf("  |lambda| = %.9f  lambda = %.9f %+.9fi  %s", m.magnitude,
                         m.eigenvalue.real(), m.eigenvalue.imag(), states.c_str()));
    }
    for (const std::string& note : l.notes) info("linearize: note: " + note);
    out = study::LinearizationJson(l, 40, o.matrix);
    if (plan.search) {
      const study::BoundarySearchOptions& search = *plan.search;
      info("linearize: bisection on " + search.key + " ...");
      const study::BoundarySearchResult b =
          study::FindStabilityBoundary(*rig, *config, options, search);
      if (b.found)
        info(
            study::Printf("linearize: predicted boundary %s = %.6g (stable %s it; bracket %.6g .. "
                          "%.6g, %zu linearisations)",
                          search.key.c_str(), b.boundary, b.stable_below ? "below" : "above",
                          b.stable_value, b.unstable_value, b.steps.size()));
      else
        PrintWarnings({study::Printf("linearize: no stability boundary of %s lies in [%g, %g]: %s",
                                     search.key.c_str(), search.low, search.high, b.note.c_str())});
      if (b.found && !b.note.empty()) PrintWarnings({"linearize: " + b.note});
      out["boundary"] = study::BoundarySearchJson(b);
    }
    out["command_line"] = command_line;
    out["rig"] = std::string(rig->name());
    analysis::JsonSummary::WriteTo(out, plan.out.path() / "linearization.json");
  } catch (const study::UsageError& e) {
    PrintError(std::string("linearize: ") + e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    PrintError(std::string("linearize: ") + e.what());
    return kExitRunFailed;
  }
  info("linearize: wrote " + o.out + "/linearization.json");
  return kExitOk;
}

}  // namespace

Command AddLinearizeCommand(CLI::App& app) {
  auto o = std::make_shared<LinearizeOptions>();
  Command c;
  CLI::App* cmd = c.app = app.add_subcommand(
      "linearize",
      "Linearise the loop's tick map (or its monodromy along a periodic orbit): eigenvalues, "
      "spectral radius, dominant modes, and the predicted stability boundary of one parameter");
  cmd->add_option("--rig", o->rig, RigFlagHelp())->type_name("NAME");
  AddCommonRunFlags(cmd, &o->plant, &o->integrator, &o->config_file, &o->sets, &o->out, &o->quiet);
  cmd->add_option("--about", o->about,
                  "Operating point: auto (default: point-to-point = equilibrium, else periodic "
                  "orbit) | equilibrium | periodic-orbit")
      ->type_name("KIND");
  cmd->add_option("--settle", o->settle,
                  "Run this long before linearising [s] (default 0: the config's duration; "
                  "bounded as run.duration is, with --max-rows and --max-steps)")
      ->type_name("S");
  cmd->add_option("--max-states", o->max_states, "Refuse loops with more dynamic states (400)")
      ->type_name("N");
  cmd->add_option("--modes", o->modes, "How many modes to print (8)")->type_name("N");
  o->boundary_given =
      cmd->add_option("--boundary", o->boundary_key,
                      "Predict the stability boundary of this numeric key by bisection on the "
                      "spectral radius (with --from, --to)")
          ->type_name("KEY");
  o->from_given = cmd->add_option("--from", o->from, "Bracket low end")->type_name("LO");
  o->to_given = cmd->add_option("--to", o->to, "Bracket high end")->type_name("HI");
  cmd->add_option("--tolerance", o->tolerance, "Relative width of the final bracket (1e-3)")
      ->type_name("TOL");
  cmd->add_flag("--linear", o->linear, "Bisect linearly (default: geometrically)");
  cmd->add_flag("--own-point", o->own_point,
                "Linearise each value about the operating point its own run reaches (default: "
                "about the base config's; docs/stability_analysis.md)");
  cmd->add_flag("--matrix", o->matrix, "Also write the Jacobian and state names to the JSON");
  AddResourceLimitFlags(cmd, &o->checks);
  c.run = [o](const std::vector<std::string>& command_line) { return Run(*o, command_line); };
  return c;
}

}  // namespace forcesync::cli
