#pragma once

#include <atomic>
#include <deque>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "control/intention_law.h"

namespace forcesync::control {

/// The intention laws by name: `run.controller` names one, the rigs' key tables list the keys of
/// every one. Global() holds the built-in laws — impedance (no estimator), adaptive (18), learning
/// (20), nn (21) — and whatever a program registers before it builds a config. Register before
/// running: lookups are not locked (the sweeps' worker threads read it).
class IntentionLawRegistry {
 public:
  /// The registry every config reads, with the built-in laws.
  static IntentionLawRegistry& Global();

  /// Adds `law`; std::invalid_argument if its name is empty, malformed or taken, or one of its keys
  /// is already another law's.
  void Register(IntentionLaw law);
  /// The law called `name`, or nullptr.
  const IntentionLaw* Find(std::string_view name) const;
  /// The law called `name`; std::invalid_argument "run.controller: '<name>' is unknown; allowed:
  /// …" otherwise.
  const IntentionLaw& Get(std::string_view name) const;
  /// The declaration of a law's key, or nullptr.
  const LawKey* FindKey(std::string_view key) const;
  /// The names in registration order.
  std::vector<std::string> Names() const;
  /// Every law, in registration order (references stay valid as laws are added).
  const std::deque<IntentionLaw>& laws() const { return laws_; }
  /// Counts registrations, so that a key table built from the laws knows when it is stale.
  unsigned version() const { return version_.load(std::memory_order_acquire); }

 private:
  std::deque<IntentionLaw> laws_;
  std::atomic<unsigned> version_{0};
  std::mutex mutex_;
};

/// Registers the paper's laws (called by Global() on first use).
void RegisterBuiltInLaws(IntentionLawRegistry& registry);

}  // namespace forcesync::control
