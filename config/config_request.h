#pragma once

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "config/key_table.h"

namespace forcesync::config {

/// A value given by an explicit flag (--scenario, --plant, …), applied as config key `key`.
struct FlagValue {
  std::string flag;   ///< e.g. "--plant"
  std::string key;    ///< e.g. "arm.backend"
  std::string value;  ///< as the key takes it
};

/// Where a run's keys come from. Precedence (later wins): the defaults < the YAML file < the
/// explicit flags < the --set assignments, each in the order given.
struct ConfigRequest {
  std::string config_file;  ///< "" = none
  /// YAML text to use instead of reading config_file (which then only names it in messages;
  /// "<config>" if empty). Empty = read config_file.
  std::string config_text;
  std::vector<FlagValue> flags;             ///< explicit flags that were given
  std::vector<std::string> sets;            ///< "key=value" of every --set, in order
  std::vector<std::string> forbidden_keys;  ///< keys that may not be set (paper: run.scenario, …)
  std::string forbidden_reason;             ///< why, for the error message
};

/// For every key that was set, where ("--set human.k_h=60", "run.yaml:3", "--duration 3"; keyed by
/// the canonical name), and the warnings the resolution found (one line each: a deprecated key
/// spelling, where it was used and its new name).
struct KeyOrigins {
  std::map<std::string, std::string> where;
  std::vector<std::string> warnings;
};

/// Sets one key: returns its canonical name and a deprecation warning (KeyTable::Set), throws
/// std::invalid_argument for an unknown key or a bad value.
using KeySetter = std::function<KeyAssignment(std::string_view key, std::string_view value)>;

/// Applies `request` through `set` in precedence order. The YAML file is read first (its size,
/// kind, depth, aliases and duplicates checked by YamlConfigReader), so that a hostile file is
/// refused before anything else. Throws UsageError: a --set without '=', an unknown key or a bad
/// value (the setter's message, prefixed by where the assignment came from), a forbidden key (any
/// spelling), a key that the YAML file sets twice under two spellings.
KeyOrigins ApplyConfigRequest(const ConfigRequest& request, const KeySetter& set);

/// "KEY=VALUE" split at the first '='; UsageError "--set '<text>': expected KEY=VALUE (e.g. …)"
/// without one.
std::pair<std::string, std::string> SplitAssignment(std::string_view text,
                                                    std::string_view example = "human.k_h=60");

/// `message` (a refusal such as "human.k_h = -1 is out of range; allowed: > 0 N/m") with where each
/// key it names was set, from `where`: "… (set by --set human.k_h=-1)", "… (intention.omega set by
/// run.yaml:3)". The key the message starts with comes first.
std::string WithOrigins(const std::string& message,
                        const std::map<std::string, std::string>& where);

}  // namespace forcesync::config
