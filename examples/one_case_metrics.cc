// One case of a rig's loop through the library, as a C++ user would script it: the config from
// "key=value" words (the keys of `forcesync keys`; `rig=wrist` picks the rig, the arm by default),
// the run, and its metrics read from the result — no files written.
//
//   ./build/examples/one_case_metrics run.scenario=periodic run.controller=learning
//   arm.backend=analytic
//   ./build/examples/one_case_metrics rig=wrist run.scenario=arbitrary run.controller=nn

#include <cstdio>
#include <string>

#include "rigs/builtin_rigs.h"
#include "study/config_loader.h"
#include "study/loop_run.h"
#include "study/run_output.h"
#include "study/usage_error.h"

using namespace forcesync;

int main(int argc, char** argv) {
  rigs::RegisterBuiltInRigs();
  std::string rig_name = "arm";
  study::ConfigRequest request;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.rfind("rig=", 0) == 0)
      rig_name = word.substr(4);
    else
      request.sets.push_back(word);
  }
  const study::RigDefinition* rig = nullptr;
  std::unique_ptr<diagrams::RigConfig> config;
  try {
    rig = &study::RigRegistry::Global().Get(rig_name);
    study::ResolvedConfig resolved = study::ResolveConfig(*rig, request);
    study::ValidateConfig(*resolved.config, resolved.origin);
    // Deprecated key spellings still work; say so once, as the CLI does.
    for (const std::string& w : resolved.warnings)
      std::fprintf(stderr, "one_case_metrics: warning: %s\n", w.c_str());
    config = std::move(resolved.config);
  } catch (const study::UsageError& e) {
    std::fprintf(stderr, "one_case_metrics: %s\n", e.what());
    return 2;
  }
  const study::RunResult r = study::RunLoop(*rig, *config);
  if (!r.status.ok()) {
    std::fprintf(stderr, "one_case_metrics: %s\n", r.status.message.c_str());
    return 1;
  }
  const std::string unit = config->units().force;
  std::printf("%s: %s, %g s\n", rig_name.c_str(), study::RunLabel(*config).c_str(),
              config->EffectiveDuration());
  std::printf("f(0) = %.4f %s, f(end) = %.6f %s, RMS %.4f %s, peak %.4f %s\n",
              r.force.initial_value, unit.c_str(), r.force.final_value, unit.c_str(), r.force.rms,
              unit.c_str(), r.force.peak_abs, unit.c_str());
  if (!r.force.rms_per_period.empty()) {
    std::printf("RMS per period:");
    for (double v : r.force.rms_per_period) std::printf(" %.3f", v);
    std::printf(" %s\n", unit.c_str());
  }
  for (const study::RunMetric& m : r.metrics)
    std::printf("%s %.3g %s\n", m.label.c_str(), m.value, m.unit.c_str());
  std::printf("%s\n", study::MetricsJson(*rig, r).dump().c_str());
  return 0;
}
