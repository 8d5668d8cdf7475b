#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "config/key_table.h"
#include "control/intention_law.h"
#include "diagrams/intention_source.h"
#include "diagrams/loop_settings.h"

namespace forcesync::diagrams {

/// The configuration of one run of a rig's loop: the settings every rig shares (`loop`, declared
/// once) and, in a derived class, the rig's own (the arm's links and inner loop: ArmConfig; the
/// wrist's joint, motor and drive: WristConfig; a user's rig: theirs). Every value has a dotted key
/// in the rig's table (Keys()): the shared keys (diagrams/loop_keys.h), the keys of every
/// registered intention law, and the rig's. Validate() refuses what cannot run, naming the key, the
/// value and the allowed range. Copied with Clone(); compared with a rig's defaults with
/// ChangedKeys().
///
/// A rig derives from it, fills `loop` with its defaults in its constructor, and implements the
/// facts below; the rest is here, written once.
class RigConfig {
 public:
  virtual ~RigConfig() = default;

  LoopSettings loop;

  /// "arm", "wrist": the registration the config belongs to.
  virtual std::string_view rig_name() const = 0;
  virtual std::unique_ptr<RigConfig> Clone() const = 0;
  /// A config of the same rig at its defaults.
  virtual std::unique_ptr<RigConfig> Defaults() const = 0;
  /// The key table: built once per version of the law registry (a law registered later brings
  /// its keys). Thread-safe.
  virtual const config::KeyTable<RigConfig>& Keys() const = 0;
  virtual InteractionUnits units() const = 0;

  /// The run's length [s]: loop.duration, or the scenario's default when it is 0.
  virtual double EffectiveDuration() const = 0;
  /// How the default duration is derived ("the scenario's default", "the arbitrary scenario's
  /// one period 2 pi/intention.omega, intention.omega = …") and the key it comes from.
  virtual std::string DurationSource() const;
  virtual std::string DurationKey() const { return "run.duration"; }
  /// The period [s] of the rig's periodic intention (what learning.period = 0 means), whatever the
  /// scenario, and how it is derived ("2 pi/intention.omega with intention.omega = … rad/s").
  virtual double IntentionPeriod() const = 0;
  virtual std::string IntentionPeriodSource() const = 0;
  /// The run's intention is periodic: not point-to-point, not a recording.
  bool PeriodicIntention() const;
  /// Where the controller starts along the interaction axis (x_start of the outer loop) [m, rad].
  virtual double StartPosition() const = 0;
  /// The intention x_h(t) of the scenario (or the recorded one).
  virtual IntentionSpec Intention() const = 0;
  /// Whether a variant of the paper's laws runs (a robust term, the corrected ĉ_h law; the rig's
  /// own variants, e.g. the arm's inner loop): the documented instability regions are the laws'.
  virtual bool ModifiedLaws() const;
  /// Why the loop's tick map is not one fixed map (a world whose timing varies per tick), or "":
  /// linearisation refuses such a loop with this reason.
  virtual std::string VaryingTickMap() const { return ""; }
  /// The run's periodic clocks by key, for its cost (study::RunBudget): the controller's period
  /// and any faster one of the world's (the wrist's drive); the fastest bounds the simulator's
  /// steps.
  virtual std::vector<std::pair<std::string, double>> Clocks() const;

  /// The registered law loop.law names; std::invalid_argument if none does.
  const control::IntentionLaw& law() const;
  /// What the law is built and checked with: dt, the start, the intention's period, the variants,
  /// the keys' values.
  control::LawContext LawContextOf() const;

  /// Sets one key (any spelling); see config::KeyTable::Set. The config is unchanged on error.
  config::KeyAssignment SetValue(std::string_view key, std::string_view value);
  /// Whether `key` is read by this config's run (its law uses it and its condition holds).
  bool KeyInEffect(std::string_view key) const;
  /// Every listed key with its value.
  std::vector<config::KeyInfo> KeyInfos() const;
  /// "key=value" of every key whose value differs from Defaults().
  std::vector<std::string> ChangedKeys() const;

  /// Refuses the config unless it can run: every key in its range (the table's), the law known
  /// and its own checks (the learning period), the shared whole-config checks, then the rig's
  /// (ValidateRig). std::invalid_argument "<key> = <value> is out of range; allowed: …".
  void Validate() const;

 protected:
  RigConfig() = default;
  RigConfig(const RigConfig&) = default;
  RigConfig& operator=(const RigConfig&) = default;
  /// The rig's whole-config checks (its start pose, its drive's periods, …).
  virtual void ValidateRig() const {}
};

/// Builds a rig's key table at most once per version of the law registry, thread-safe (a rig's
/// Keys() holds one as a static).
class KeyTableCache {
 public:
  using Builder = config::KeyTable<RigConfig> (*)();
  explicit KeyTableCache(Builder build) : build_(build) {}
  const config::KeyTable<RigConfig>& Get();

 private:
  Builder build_;
  struct Built;
  Built* built_ = nullptr;  // the newest; older tables are kept (configs may hold references)
};

}  // namespace forcesync::diagrams
