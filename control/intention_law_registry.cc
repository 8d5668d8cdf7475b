#include "control/intention_law_registry.h"

#include <cctype>
#include <stdexcept>

namespace forcesync::control {

IntentionLawRegistry& IntentionLawRegistry::Global() {
  static IntentionLawRegistry* registry = [] {
    auto* r = new IntentionLawRegistry();  // never destroyed: laws outlive every config
    RegisterBuiltInLaws(*r);
    return r;
  }();
  return *registry;
}

void IntentionLawRegistry::Register(IntentionLaw law) {
  std::lock_guard<std::mutex> guard(mutex_);
  bool well_formed = !law.name.empty();
  for (char c : law.name)
    well_formed =
        well_formed && (std::islower(static_cast<unsigned char>(c)) ||
                        std::isdigit(static_cast<unsigned char>(c)) || c == '_' || c == '-');
  if (!well_formed)
    throw std::invalid_argument("intention law '" + law.name +
                                "': a name is lower-case letters, digits, '_' and '-'");
  if (Find(law.name) != nullptr)
    throw std::invalid_argument("intention law '" + law.name + "' is registered already");
  for (const LawKey& k : law.keys) {
    if (const LawKey* other = FindKey(k.key))
      throw std::invalid_argument("intention law '" + law.name + "': key '" + k.key +
                                  "' is declared already (" + other->help + ")");
    if (k.key.find('.') == std::string::npos)
      throw std::invalid_argument("intention law '" + law.name + "': key '" + k.key +
                                  "' is not dotted (e.g. '" + law.name + ".gamma')");
  }
  if (!law.gamma_key.empty()) {
    bool declared = false;
    for (const LawKey& k : law.keys) declared = declared || k.key == law.gamma_key;
    if (!declared)
      throw std::invalid_argument("intention law '" + law.name + "': its gamma key '" +
                                  law.gamma_key + "' is not one of its keys");
  }
  if (law.theorem != LyapunovTheorem::kNone && !law.build)
    throw std::invalid_argument("intention law '" + law.name +
                                "': a Lyapunov theorem needs an estimator block");
  laws_.push_back(std::move(law));
  version_.fetch_add(1, std::memory_order_release);
}

const IntentionLaw* IntentionLawRegistry::Find(std::string_view name) const {
  for (const IntentionLaw& l : laws_)
    if (l.name == name) return &l;
  return nullptr;
}

const IntentionLaw& IntentionLawRegistry::Get(std::string_view name) const {
  if (const IntentionLaw* l = Find(name)) return *l;
  std::string allowed;
  for (const IntentionLaw& l : laws_) allowed += (allowed.empty() ? "" : ", ") + l.name;
  throw std::invalid_argument("run.controller: '" + std::string(name) +
                              "' is unknown; allowed: " + allowed);
}

const LawKey* IntentionLawRegistry::FindKey(std::string_view key) const {
  for (const IntentionLaw& l : laws_)
    for (const LawKey& k : l.keys)
      if (k.key == key) return &k;
  return nullptr;
}

std::vector<std::string> IntentionLawRegistry::Names() const {
  std::vector<std::string> names;
  for (const IntentionLaw& l : laws_) names.push_back(l.name);
  return names;
}

}  // namespace forcesync::control
