#include "study/linearization_plan.h"

#include "config/renamed_keys.h"
#include "config/value_text.h"
#include "study/rig_definition.h"
#include "study/run_output.h"
#include "study/simulation_run.h"
#include "study/usage_error.h"

namespace forcesync::study {

LinearizationPlan PlanLinearization(const RigDefinition& rig, const LinearizationRequest& request) {
  if (request.out.empty()) throw UsageError("--out DIR is required");
  LinearizationPlan plan;
  plan.rig = &rig;
  ResolvedConfig resolved = ResolveConfig(rig, request.config);
  ValidateConfig(*resolved.config, resolved.origin);
  plan.warnings = resolved.warnings;
  if (!request.integrator.empty() && request.integrator != "rk4")
    throw UsageError(
        "--integrator: the linearisation integrates with rk4 (fixed step); "
        "set its step with --set integrator.fixed_step=H");
  plan.options.kind = ParseOperatingPointKind(request.about);
  if (!(request.settle >= 0))
    throw UsageError(Printf("--settle %g: a settle time must be >= 0 s (0: the config's duration)",
                            request.settle));
  if (request.max_states < 1)
    throw UsageError(Printf("--max-states %d: allowed: a whole number >= 1", request.max_states));
  if (request.modes < 0)
    throw UsageError(Printf("--modes %d: allowed: a whole number >= 0", request.modes));
  plan.options.settle_time = request.settle;
  plan.options.max_states = request.max_states;

  // The run to the operating point costs what a run of that length costs: its duration, rows
  // and steps within the same budget as run.duration's.
  {
    std::unique_ptr<diagrams::RigConfig> settle_run = resolved.config->Clone();
    std::map<std::string, std::string> origin = resolved.origin;
    if (request.settle > 0) {
      const std::string text = config::FormatNumber(request.settle);
      try {
        settle_run->SetValue("run.duration", text);
      } catch (const std::exception& e) {
        throw UsageError(std::string("--settle ") + text + ": " + e.what() +
                         " (the settle time is bounded as run.duration is)");
      }
      origin["run.duration"] = "--settle " + text;
    }
    const CheckedRun checked = CheckRun(rig, *settle_run, origin, request.limits);
    plan.warnings.insert(plan.warnings.end(), checked.unused.begin(), checked.unused.end());
  }

  if (request.boundary) {
    const std::string& given = *request.boundary;
    if (given.empty())
      throw UsageError("--boundary \"\": give a numeric key of the rig '" +
                       std::string(rig.name()) + "' (see 'forcesync keys --rig " +
                       std::string(rig.name()) + "')");
    const config::KeyEntry<diagrams::RigConfig>* e = resolved.config->Keys().Find(given);
    if (e == nullptr || !e->number || !e->replaced_by.empty())
      throw UsageError("--boundary " + given + ": not a numeric key of the rig '" +
                       std::string(rig.name()) + "' (see 'forcesync keys --rig " +
                       std::string(rig.name()) + "')");
    BoundarySearchOptions search;
    search.key = e->key;
    if (search.key != given)
      plan.warnings.push_back("--boundary " + given + ": " +
                              config::DeprecationMessage(given, search.key));
    if (!request.from || !request.to)
      throw UsageError("--boundary " + given + " needs the bracket --from LO --to HI (LO < HI)");
    search.low = *request.from;
    search.high = *request.to;
    search.log = !request.linear;
    search.own_operating_point = request.own_point;
    search.relative_tolerance = request.tolerance;
    if (!resolved.config->KeyInEffect(search.key)) {
      const std::vector<std::string> unused =
          UnusedKeys(*resolved.config, {{search.key, "--boundary " + given}});
      plan.warnings.insert(plan.warnings.end(), unused.begin(), unused.end());
    }
    try {
      CheckBoundarySearch(rig, *resolved.config, plan.options, search);
    } catch (const UsageError& e) {
      throw UsageError("--boundary " + given + " --from " + config::FormatNumber(search.low) +
                       " --to " + config::FormatNumber(search.high) + ": " + e.what());
    }
    plan.search = search;
  } else if (request.from || request.to) {
    throw UsageError(std::string(request.from ? "--from" : "--to") +
                     " without --boundary KEY: the bracket is of a key's values (--boundary KEY "
                     "--from LO --to HI)");
  } else if (request.own_point) {
    throw UsageError(
        "--own-point without --boundary KEY: it says where the search's linearisations are "
        "taken (--boundary KEY --from LO --to HI --own-point)");
  }
  CheckLinearizable(rig, *resolved.config, plan.options);
  plan.config = std::move(resolved.config);
  plan.out = OutputDirectory::Prepare(request.out);
  return plan;
}

}  // namespace forcesync::study
