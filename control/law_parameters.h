#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "config/interval.h"

namespace forcesync::control {

class LawParameters;

/// One config key an intention law brings ("adaptive.gamma", "learning.seed", "nn.bases"): the
/// rigs' key tables list it, `--set` and YAML set it, and the law reads it when its block is built.
/// Help texts and units may say {force}, {position}, {velocity}: each rig puts its own units there
/// (N, m, m/s for the arm's axis; N m, rad, rad/s for a joint).
struct LawKey {
  enum class Kind { kNumber, kWhole, kFlag, kChoice };
  std::string key;
  std::string help;
  Kind kind = Kind::kNumber;
  double default_number = 0.0;     ///< kNumber, kWhole, kFlag (0/1)
  std::string default_text;        ///< kChoice
  config::Interval interval;       ///< kNumber: the allowed values
  std::int64_t lo = 0, hi = 0;     ///< kWhole
  std::vector<std::string> names;  ///< kChoice
  /// When the key is in effect within its law (null = always): `condition` in words.
  std::string condition;
  std::function<bool(const LawParameters&)> applies;

  static LawKey Number(std::string key, std::string help, double value, config::Interval allowed);
  static LawKey Whole(std::string key, std::string help, std::int64_t value, std::int64_t lo,
                      std::int64_t hi);
  static LawKey Flag(std::string key, std::string help, bool value);
  static LawKey Choice(std::string key, std::string help, std::vector<std::string> names,
                       std::string value);
};

/// The values of the registered laws' keys in one config. A key without a value of its own reads
/// its law's default (so a law registered after the config was made still has its values); a rig
/// sets its own defaults over those (the wrist's adaptive.gamma = 0.06).
class LawParameters {
 public:
  /// Numbers, whole numbers and flags (0/1).
  void SetNumber(std::string_view key, double value);
  void SetText(std::string_view key, std::string value);
  /// The value of `key`, or its registered default; std::logic_error for a key no law declares.
  double Number(std::string_view key) const;
  const std::string& Text(std::string_view key) const;
  bool Flag(std::string_view key) const { return Number(key) != 0.0; }
  long Whole(std::string_view key) const { return static_cast<long>(Number(key)); }

 private:
  std::map<std::string, double, std::less<>> numbers_;
  std::map<std::string, std::string, std::less<>> texts_;
};

}  // namespace forcesync::control
