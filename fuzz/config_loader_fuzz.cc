// Fuzz target for the YAML config loader and the --set parser (study::ResolveConfig and what a
// run plans before it starts from its config: ValidateConfig, RunBudget::Check, UnusedKeys), for
// the arm's and the wrist's configs. (The rigs' documented instability regions are read from the
// same configs by rigs/; their tests are tests/rigs/known_instabilities_test.cc.) The input is read
// twice: as the text of a YAML config file, and line by line as
// --set assignments. Whatever the input, the only way out is a result or a study::UsageError (a
// one-line refusal): any other exception, a crash, a hang or an unbounded allocation is a bug
// (the fuzzer's -rss_limit_mb and -timeout catch the last two). The corpus holds the inputs of
// issue 8's table (alias bombs, deep nests, duplicate keys, extra documents, the rates and
// durations that hung or filled the disk).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "diagrams/arm_config.h"
#include "diagrams/wrist_config.h"
#include "study/config_loader.h"
#include "study/run_budget.h"
#include "study/usage_error.h"

namespace {

using forcesync::study::ConfigRequest;
using forcesync::study::UsageError;

template <class Config>
void Plan(const ConfigRequest& request) {
  try {
    const auto resolved = forcesync::study::ResolveConfig(std::make_unique<Config>(), request);
    const forcesync::diagrams::RigConfig& config = *resolved.config;
    forcesync::study::ValidateConfig(config, resolved.origin);
    const auto budget = forcesync::study::RunBudget::Of(config, config.Clocks(), 24);
    budget.Check(forcesync::study::ResourceLimits{}, resolved.origin);
    (void)forcesync::study::UnusedKeys(config, resolved.origin);
    if (!(budget.rows <= 1e6)) __builtin_trap();  // Check let an unbounded run through
  } catch (const UsageError&) {
    // The expected refusal.
  } catch (...) {
    __builtin_trap();  // any other exception escapes the CLI's contract
  }
}

void PlanBothRigs(const ConfigRequest& request) {
  Plan<forcesync::diagrams::ArmConfig>(request);
  Plan<forcesync::diagrams::WristConfig>(request);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (!text.empty()) {
    ConfigRequest yaml;
    yaml.config_file = "fuzz.yaml";  // names the text in messages; never read from disk
    yaml.config_text = text;
    PlanBothRigs(yaml);
  }
  ConfigRequest sets;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line) && sets.sets.size() < 64;)
    sets.sets.push_back(line);
  sets.forbidden_keys = {"run.scenario"};  // as `paper` has them
  sets.forbidden_reason = "fuzz";
  PlanBothRigs(sets);
  return 0;
}
