#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace forcesync::config {

/// A key renamed in an earlier release: `old_key` is still accepted and means `new_key` (with a
/// warning, DeprecationMessage). docs/cli.md, "Deprecations", lists them.
struct RenamedKey {
  const char* old_key;
  const char* new_key;
};
/// Every renamed key: release 0.1's one-word spellings (scenario → run.scenario, controller →
/// run.controller, duration → run.duration, controller_period → controller.period, log_period →
/// log.period, integrator → integrator.method).
std::span<const RenamedKey> RenamedKeys();
/// The new name of a deprecated spelling, or nullopt.
std::optional<std::string_view> NewNameOf(std::string_view old_key);
/// The canonical name of `key`: its new name if it is a deprecated spelling, else `key`.
std::string_view CanonicalKey(std::string_view key);
/// "key 'controller_period' is deprecated: use 'controller.period' (the old name is accepted
/// until forcesync 0.3)"; `replacement` may name several keys, comma-separated ("adaptive.gamma,
/// learning.gamma, nn.gamma"), each quoted in the message.
std::string DeprecationMessage(std::string_view old_key, std::string_view replacement);

}  // namespace forcesync::config
