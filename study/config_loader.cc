#include "study/config_loader.h"

#include "study/rig_definition.h"
#include "study/usage_error.h"

namespace forcesync::study {

ResolvedConfig::ResolvedConfig(const ResolvedConfig& other)
    : config(other.config ? other.config->Clone() : nullptr),
      origin(other.origin),
      warnings(other.warnings) {}

ResolvedConfig& ResolvedConfig::operator=(const ResolvedConfig& other) {
  if (this != &other) {
    config = other.config ? other.config->Clone() : nullptr;
    origin = other.origin;
    warnings = other.warnings;
  }
  return *this;
}

ResolvedConfig ResolveConfig(std::unique_ptr<diagrams::RigConfig> base,
                             const ConfigRequest& request) {
  ResolvedConfig out;
  out.config = std::move(base);
  diagrams::RigConfig& config = *out.config;
  // A flag stands for a key; a rig without that key has nothing for the flag to set.
  for (const FlagValue& f : request.flags)
    if (!config.Keys().Has(f.key))
      throw UsageError(f.flag + " " + f.value + ": not for the rig '" +
                       std::string(config.rig_name()) + "' (it has no key '" + f.key + "')");
  config::KeyOrigins origins = config::ApplyConfigRequest(
      request,
      [&](std::string_view key, std::string_view value) { return config.SetValue(key, value); });
  out.origin = std::move(origins.where);
  out.warnings = std::move(origins.warnings);
  return out;
}

void ValidateConfig(const diagrams::RigConfig& config,
                    const std::map<std::string, std::string>& origin) {
  try {
    config.Validate();
  } catch (const std::exception& e) {
    throw UsageError(config::WithOrigins(e.what(), origin));
  }
}

std::vector<std::string> UnusedKeys(const diagrams::RigConfig& config,
                                    const std::map<std::string, std::string>& origin) {
  std::vector<std::string> out;
  for (const auto& [key, where] : origin) {
    if (config.KeyInEffect(key)) continue;
    const config::KeyEntry<diagrams::RigConfig>* e = config.Keys().Find(key);
    out.push_back(where + ": key '" + key + "' is not used by this run (controller " +
                  config.loop.law + ", scenario " +
                  std::string(diagrams::ToString(config.loop.scenario)) +
                  "); it is read by: " + (e ? e->UsedByText() : std::string("?")));
  }
  return out;
}

}  // namespace forcesync::study
