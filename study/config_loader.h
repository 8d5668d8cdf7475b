#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "config/config_request.h"
#include "diagrams/rig_config.h"
#include "study/rig_definition.h"

namespace forcesync::study {

using config::ConfigRequest;
using config::FlagValue;

/// The config of a run of a rig, for every key that was set where it was set ("--set …",
/// "FILE:LINE", "--duration 3"; keyed by the canonical name), and the warnings the resolution
/// found (one line each: a deprecated key spelling, where it was used and its new name), which the
/// CLI prints once and summary.json keeps.
struct ResolvedConfig {
  std::unique_ptr<diagrams::RigConfig> config;
  std::map<std::string, std::string> origin;
  std::vector<std::string> warnings;

  ResolvedConfig() = default;
  ResolvedConfig(ResolvedConfig&&) = default;
  ResolvedConfig& operator=(ResolvedConfig&&) = default;
  ResolvedConfig(const ResolvedConfig& other);
  ResolvedConfig& operator=(const ResolvedConfig& other);
};

/// Applies `request` over `base` (a rig's defaults; config::ApplyConfigRequest: defaults < YAML <
/// flags < --set) with its key table. Throws UsageError: a --set without '=', an unknown key or a
/// bad value (the key's message, prefixed by where the assignment came from), a forbidden key, a
/// key the YAML file sets twice under two spellings, and a flag the rig has no key for ("--plant
/// analytic: not for the rig 'wrist' (it has no key 'arm.backend')"). Does not call Validate().
ResolvedConfig ResolveConfig(std::unique_ptr<diagrams::RigConfig> base,
                             const ConfigRequest& request);
/// The same over `rig`'s defaults (inline: the config layer alone, as the fuzz target builds it,
/// needs no rig).
inline ResolvedConfig ResolveConfig(const RigDefinition& rig, const ConfigRequest& request) {
  return ResolveConfig(rig.NewConfig(), request);
}

/// Runs config.Validate(); on failure throws UsageError with its message and, for every key the
/// message names that was set explicitly, where it was set ("… (set by --set human.k_h=-1)",
/// "… (intention.omega set by run.yaml:3)").
void ValidateConfig(const diagrams::RigConfig& config,
                    const std::map<std::string, std::string>& origin);

/// The explicitly set keys (`origin`) that the run of `config` does not read — another law's gain,
/// integrator.fixed_step with CVODE, intention.target in a periodic run — as one line each
/// ("--set nn.width=3: key 'nn.width' is not used by this run (controller adaptive, scenario
/// point-to-point); it is read by: nn").
std::vector<std::string> UnusedKeys(const diagrams::RigConfig& config,
                                    const std::map<std::string, std::string>& origin);

}  // namespace forcesync::study
