#include "control/law_parameters.h"

#include <stdexcept>

#include "control/intention_law_registry.h"

namespace forcesync::control {

LawKey LawKey::Number(std::string key, std::string help, double value, config::Interval allowed) {
  LawKey k;
  k.key = std::move(key);
  k.help = std::move(help);
  k.kind = Kind::kNumber;
  k.default_number = value;
  k.interval = std::move(allowed);
  return k;
}

LawKey LawKey::Whole(std::string key, std::string help, std::int64_t value, std::int64_t lo,
                     std::int64_t hi) {
  LawKey k;
  k.key = std::move(key);
  k.help = std::move(help);
  k.kind = Kind::kWhole;
  k.default_number = static_cast<double>(value);
  k.lo = lo;
  k.hi = hi;
  return k;
}

LawKey LawKey::Flag(std::string key, std::string help, bool value) {
  LawKey k;
  k.key = std::move(key);
  k.help = std::move(help);
  k.kind = Kind::kFlag;
  k.default_number = value ? 1.0 : 0.0;
  return k;
}

LawKey LawKey::Choice(std::string key, std::string help, std::vector<std::string> names,
                      std::string value) {
  LawKey k;
  k.key = std::move(key);
  k.help = std::move(help);
  k.kind = Kind::kChoice;
  k.names = std::move(names);
  k.default_text = std::move(value);
  return k;
}

void LawParameters::SetNumber(std::string_view key, double value) {
  numbers_.insert_or_assign(std::string(key), value);
}

void LawParameters::SetText(std::string_view key, std::string value) {
  texts_.insert_or_assign(std::string(key), std::move(value));
}

double LawParameters::Number(std::string_view key) const {
  if (const auto it = numbers_.find(key); it != numbers_.end()) return it->second;
  if (const LawKey* k = IntentionLawRegistry::Global().FindKey(key)) return k->default_number;
  throw std::logic_error("no intention law declares the key '" + std::string(key) + "'");
}

const std::string& LawParameters::Text(std::string_view key) const {
  if (const auto it = texts_.find(key); it != texts_.end()) return it->second;
  if (const LawKey* k = IntentionLawRegistry::Global().FindKey(key)) return k->default_text;
  throw std::logic_error("no intention law declares the key '" + std::string(key) + "'");
}

}  // namespace forcesync::control
