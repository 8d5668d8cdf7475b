#include "config/renamed_keys.h"

namespace forcesync::config {

std::span<const RenamedKey> RenamedKeys() {
  static constexpr RenamedKey kRenamed[] = {
      {"scenario", "run.scenario"}, {"controller", "run.controller"},
      {"duration", "run.duration"}, {"controller_period", "controller.period"},
      {"log_period", "log.period"}, {"integrator", "integrator.method"},
  };
  return kRenamed;
}

std::optional<std::string_view> NewNameOf(std::string_view old_key) {
  for (const RenamedKey& r : RenamedKeys())
    if (old_key == r.old_key) return std::string_view(r.new_key);
  return std::nullopt;
}

std::string_view CanonicalKey(std::string_view key) {
  const auto renamed = NewNameOf(key);
  return renamed ? *renamed : key;
}

std::string DeprecationMessage(std::string_view old_key, std::string_view replacement) {
  std::string use;
  for (std::size_t begin = 0; begin <= replacement.size();) {
    std::size_t end = replacement.find(',', begin);
    if (end == std::string_view::npos) end = replacement.size();
    std::string_view key = replacement.substr(begin, end - begin);
    while (!key.empty() && key.front() == ' ') key.remove_prefix(1);
    if (!use.empty()) use += ", ";
    use += "'" + std::string(key) + "'";
    begin = end + 1;
  }
  return "key '" + std::string(old_key) + "' is deprecated: use " + use +
         " (the old name is accepted until forcesync 0.3)";
}

}  // namespace forcesync::config
