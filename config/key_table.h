#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "config/interval.h"
#include "config/renamed_keys.h"
#include "config/value_text.h"

/// The key system: every setting of every command is a dotted key of a table, declared once with
/// its getter and setter, its meaning, its allowed values (checked from the table for numbers), who
/// reads it and when it is in effect. From the one declaration come YAML loading, `--set`,
/// `forcesync keys`, docs/cli.md, validation and the summaries' parameter lists.
namespace forcesync::config {

/// One row of `forcesync keys`.
struct KeyInfo {
  std::string key;
  std::string value;    ///< the current value as text ("" = unset)
  std::string help;     ///< its meaning, with its unit
  std::string allowed;  ///< "point-to-point | periodic", "> 0 s"
  std::string used_by;  ///< who reads it and when: "all", "learning", "nn; sensor.noise > 0"
  bool required = false;
  /// A numeric key's value (NaN for the others, and when unset): summaries print it as a number.
  double number = std::numeric_limits<double>::quiet_NaN();
};

/// What a KeyTable::Set did: the key's canonical name, and a warning when a deprecated spelling
/// was used ("" otherwise).
struct KeyAssignment {
  std::string key;
  std::string warning;
};

/// One dotted key of a config struct `Config`.
template <class Config>
struct KeyEntry {
  std::string key;
  std::string help;
  std::function<std::string(const Config&)> get;
  /// Parses `value` and assigns it; must leave the config unchanged when it throws (parse first).
  std::function<void(Config&, std::string_view key, std::string_view value)> set;
  std::string allowed = {};
  /// A numeric key: its value, checked against `interval` by KeyTable::CheckRanges (unset: the
  /// config's own validation checks it, if it needs checking).
  std::function<double(const Config&)> number = {};
  std::optional<Interval> interval = {};
  /// A whole-number key: [lo, hi], checked with its integrality by KeyTable::CheckRanges.
  std::optional<std::pair<std::int64_t, std::int64_t>> whole_range = {};
  /// Who reads the key: "all", or the laws whose loop reads it ("learning"); `used` says whether
  /// the config's run is one of them (null = all).
  std::string used_by = "all";
  std::function<bool(const Config&)> used = {};
  /// When the key is in effect besides who reads it (the scenario, the integrator, the drive
  /// mode): `condition` in words, `applies` the test (null = always).
  std::string condition = {};
  std::function<bool(const Config&)> applies = {};
  /// A value the user must give (a rig file's bus, units and limits): `forcesync keys` says so.
  bool required = false;
  /// A deprecated key kept working: the keys to use instead (it is not listed; setting it warns).
  std::string replaced_by = {};

  KeyEntry&& Allowed(Interval i) && {
    allowed = i.Text();
    interval = std::move(i);
    return std::move(*this);
  }
  KeyEntry&& Allowed(std::string text) && {
    allowed = std::move(text);
    return std::move(*this);
  }
  KeyEntry&& UsedBy(std::string who, std::function<bool(const Config&)> test) && {
    used_by = std::move(who);
    used = std::move(test);
    return std::move(*this);
  }
  KeyEntry&& When(std::string text, std::function<bool(const Config&)> in_effect) && {
    condition = std::move(text);
    applies = std::move(in_effect);
    return std::move(*this);
  }
  KeyEntry&& Required() && {
    required = true;
    return std::move(*this);
  }
  /// A deprecated spelling of the keys `replacements` (comma-separated: "adaptive.gamma,
  /// learning.gamma"), which its setter sets.
  KeyEntry&& Deprecated(std::string replacements) && {
    replaced_by = std::move(replacements);
    return std::move(*this);
  }

  /// Whether the key matters for `config` (who reads it runs, and it applies).
  bool InEffect(const Config& config) const {
    return (!used || used(config)) && (!applies || applies(config));
  }
  /// "learning; rk4": who reads it, and when.
  std::string UsedByText() const { return used_by + (condition.empty() ? "" : "; " + condition); }
};

/// The keys of a config struct, in the order `forcesync keys` lists them.
template <class Config>
class KeyTable {
 public:
  /// Appends `entry`; std::logic_error if its key is already in the table (a declaration slip).
  void Add(KeyEntry<Config> entry) {
    if (!index_.emplace(entry.key, entries_.size()).second)
      throw std::logic_error("key '" + entry.key + "' is declared twice");
    entries_.push_back(std::move(entry));
  }
  void Append(std::vector<KeyEntry<Config>> entries) {
    for (KeyEntry<Config>& e : entries) Add(std::move(e));
  }

  /// The entry of `key` (any spelling: a renamed key finds its new name), or nullptr.
  const KeyEntry<Config>* Find(std::string_view key) const {
    const auto it = index_.find(std::string(CanonicalKey(key)));
    return it == index_.end() ? nullptr : &entries_[it->second];
  }
  bool Has(std::string_view key) const { return Find(key) != nullptr; }

  /// Sets `key` of `config` (unchanged on error). Throws std::invalid_argument naming the key and,
  /// for an unknown key, listing the known ones; for a bad value, saying what is allowed.
  KeyAssignment Set(Config& config, std::string_view key, std::string_view value) const {
    const KeyEntry<Config>* e = Find(key);
    if (e == nullptr) throw std::invalid_argument(UnknownKeyMessage(key));
    e->set(config, e->key, value);
    KeyAssignment a{e->key, ""};
    if (!e->replaced_by.empty())
      a.warning = DeprecationMessage(key, e->replaced_by);
    else if (key != e->key)
      a.warning = DeprecationMessage(key, e->key);
    return a;
  }
  /// "unknown key 'x'; known keys: a, b, …".
  std::string UnknownKeyMessage(std::string_view key) const {
    std::string known;
    for (const KeyEntry<Config>& e : entries_)
      if (e.replaced_by.empty()) known += (known.empty() ? "" : ", ") + e.key;
    return "unknown key '" + std::string(key) + "'; known keys: " + known;
  }

  /// Checks every numeric key that has an interval; std::invalid_argument "<key> = <value> is out
  /// of range; allowed: <range>" for the first that is outside it.
  void CheckRanges(const Config& config) const {
    for (const KeyEntry<Config>& e : entries_)
      if (e.number && e.replaced_by.empty()) {
        const double v = e.number(config);
        if (e.interval) Require(e.interval->Contains(v), e.key, v, e.interval->Text());
        if (e.whole_range)
          Require(v == std::floor(v) && v >= static_cast<double>(e.whole_range->first) &&
                      v <= static_cast<double>(e.whole_range->second),
                  e.key, v, e.allowed);
      }
  }
  /// Whether `key` (any spelling) is read by `config`'s run; false for an unknown key.
  bool InEffect(const Config& config, std::string_view key) const {
    const KeyEntry<Config>* e = Find(key);
    return e != nullptr && e->InEffect(config);
  }
  /// Every listed key (not the deprecated ones) with its value in `config`.
  std::vector<KeyInfo> Infos(const Config& config) const {
    std::vector<KeyInfo> out;
    for (const KeyEntry<Config>& e : entries_)
      if (e.replaced_by.empty())
        out.push_back({e.key, e.get(config), e.help, e.allowed, e.UsedByText(), e.required,
                       e.number ? e.number(config) : std::numeric_limits<double>::quiet_NaN()});
    return out;
  }
  const std::vector<KeyEntry<Config>>& entries() const { return entries_; }

 private:
  std::vector<KeyEntry<Config>> entries_;
  std::unordered_map<std::string, std::size_t> index_;
};

// ----------------------------------------------------------------------------- entry makers
//
// Each takes `ref`, a callable `Config& → T&` naming the field (a member, or one nested deeper):
// NumberKey<C>("human.k_h", "limb stiffness [N/m]", [](C& c) -> double& { return c.k_h; }).

namespace key_detail {
template <class Config, class Ref>
using FieldOf = std::remove_reference_t<std::invoke_result_t<Ref, Config&>>;
template <class Config, class Ref>
decltype(auto) Read(const Ref& ref, const Config& c) {
  return ref(const_cast<Config&>(c));  // the getter reads through the same accessor
}
}  // namespace key_detail

/// A double: any number ParseNumber reads; its range is the interval given with .Allowed().
template <class Config, class Ref>
KeyEntry<Config> NumberKey(std::string key, std::string help, Ref ref) {
  KeyEntry<Config> e{std::move(key), std::move(help),
                     [ref](const Config& c) { return FormatNumber(key_detail::Read(ref, c)); },
                     [ref](Config& c, std::string_view k, std::string_view v) {
                       const double parsed = ParseNumber(k, v);
                       ref(c) = parsed;
                     }};
  e.number = [ref](const Config& c) { return static_cast<double>(key_detail::Read(ref, c)); };
  return e;
}

/// A whole number in [lo, hi] (any integer field), checked when it is set.
template <class Config, class Ref>
KeyEntry<Config> WholeKey(std::string key, std::string help, Ref ref, std::int64_t lo,
                          std::int64_t hi) {
  using T = key_detail::FieldOf<Config, Ref>;
  KeyEntry<Config> e{std::move(key), std::move(help),
                     [ref](const Config& c) {
                       return std::to_string(static_cast<std::int64_t>(key_detail::Read(ref, c)));
                     },
                     [ref, lo, hi](Config& c, std::string_view k, std::string_view v) {
                       const std::int64_t parsed = ParseWhole(k, v, lo, hi);
                       ref(c) = static_cast<T>(parsed);
                     }};
  e.number = [ref](const Config& c) { return static_cast<double>(key_detail::Read(ref, c)); };
  e.whole_range = std::pair{lo, hi};
  e.allowed = "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  return e;
}

/// A boolean (ParseBool's spellings), shown as true | false.
template <class Config, class Ref>
KeyEntry<Config> FlagKey(std::string key, std::string help, Ref ref) {
  KeyEntry<Config> e{
      std::move(key), std::move(help),
      [ref](const Config& c) { return std::string(BoolText(key_detail::Read(ref, c))); },
      [ref](Config& c, std::string_view k, std::string_view v) {
        const bool parsed = ParseBool(k, v);
        ref(c) = parsed;
      }};
  e.allowed = "true | false";
  return e;
}

/// Free text (a file path, a URI), checked by `check` (may be null) when it is set.
template <class Config, class Ref>
KeyEntry<Config> TextKey(
    std::string key, std::string help, Ref ref,
    std::function<void(std::string_view key, std::string_view value)> check = {}) {
  return KeyEntry<Config>{std::move(key), std::move(help),
                          [ref](const Config& c) { return std::string(key_detail::Read(ref, c)); },
                          [ref, check](Config& c, std::string_view k, std::string_view v) {
                            if (check) check(k, v);
                            ref(c) = std::string(v);
                          }};
}

/// One of a list of names, each standing for a value of the field (an enum, a string, …).
template <class Config, class Ref, class T = key_detail::FieldOf<Config, Ref>>
KeyEntry<Config> ChoiceKey(std::string key, std::string help, Ref ref,
                           std::vector<std::pair<std::string_view, T>> choices) {
  std::vector<std::string_view> names;
  for (const auto& [name, value] : choices) names.push_back(name);
  KeyEntry<Config> e{std::move(key), std::move(help),
                     [ref, choices](const Config& c) {
                       const T& now = key_detail::Read(ref, c);
                       for (const auto& [name, value] : choices)
                         if (value == now) return std::string(name);
                       return std::string("?");
                     },
                     [ref, choices, names](Config& c, std::string_view k, std::string_view v) {
                       const std::size_t i = ParseChoice(k, v, names);
                       ref(c) = choices[i].second;
                     }};
  e.allowed = ChoicesText(names);
  return e;
}

/// A duration [s] that the device holds in whole milliseconds, in [lo_ms, hi_ms].
template <class Config, class Ref>
KeyEntry<Config> MillisecondsKey(std::string key, std::string help, Ref ref, std::int64_t lo_ms,
                                 std::int64_t hi_ms) {
  KeyEntry<Config> e{
      std::move(key), std::move(help),
      [ref](const Config& c) {
        return FormatNumber(static_cast<double>(key_detail::Read(ref, c).count()) / 1000.0);
      },
      [ref, lo_ms, hi_ms](Config& c, std::string_view k, std::string_view v) {
        const auto parsed = ParseMilliseconds(k, v, lo_ms, hi_ms);
        ref(c) = parsed;
      }};
  e.allowed = "whole ms from " + FormatNumber(static_cast<double>(lo_ms) / 1000.0) + " to " +
              FormatNumber(static_cast<double>(hi_ms) / 1000.0) + " s";
  return e;
}

/// `entry`, a key of the config `Inner`, as a key `key` of `Outer`, whose part it reaches by
/// `part` (a generic lambda returning the part of an `Outer&` or a `const Outer&`): one
/// declaration serves every place a config is embedded (an arm's two joints each have the
/// wrist's drive keys under "jointJ.").
template <class Outer, class Inner, class Part>
KeyEntry<Outer> Rebased(const KeyEntry<Inner>& entry, std::string key, Part part) {
  KeyEntry<Outer> o;
  o.key = std::move(key);
  o.help = entry.help;
  o.allowed = entry.allowed;
  o.interval = entry.interval;
  o.whole_range = entry.whole_range;
  o.used_by = entry.used_by;
  o.condition = entry.condition;
  o.required = entry.required;
  o.replaced_by = entry.replaced_by;
  o.get = [get = entry.get, part](const Outer& c) { return get(part(c)); };
  o.set = [set = entry.set, part](Outer& c, std::string_view k, std::string_view v) {
    set(part(c), k, v);
  };
  if (entry.number)
    o.number = [number = entry.number, part](const Outer& c) { return number(part(c)); };
  if (entry.used) o.used = [used = entry.used, part](const Outer& c) { return used(part(c)); };
  if (entry.applies)
    o.applies = [applies = entry.applies, part](const Outer& c) { return applies(part(c)); };
  return o;
}

/// The key table's problems of `config`: each required key unset ("K is missing: help"), each
/// numeric value outside what its key allows ("K = V is out of range; allowed: …"), for the keys
/// `select` accepts (by name). The rules between keys are the config's own.
template <class Config, class Select>
std::vector<std::string> KeyTableProblems(const KeyTable<Config>& table, const Config& config,
                                          Select select) {
  std::vector<std::string> out;
  for (const KeyEntry<Config>& e : table.entries()) {
    if (!select(e.key)) continue;
    const std::string value = e.get(config);
    if (value.empty()) {
      if (e.required) out.push_back(e.key + " is missing: " + e.help);
      continue;
    }
    if (e.number && e.interval && !e.interval->Contains(e.number(config)))
      out.push_back(e.key + " = " + value + " is out of range; allowed: " + e.allowed);
  }
  return out;
}

}  // namespace forcesync::config
