#pragma once

#include <functional>
#include <string>
#include <vector>

#include "control/estimator_ports.h"
#include "control/intention_estimate.h"
#include "control/intention_law_options.h"
#include "control/law_parameters.h"

namespace forcesync::systems {
class DiagramBuilder;
}  // namespace forcesync::systems

namespace forcesync::control {

/// The stability statement of docs/equations.md §5 that a law's estimator satisfies, watched along
/// a run by diagrams::StabilityMonitors.
enum class LyapunovTheorem {
  kNone,      ///< no Lyapunov function is claimed (the impedance baseline, a user's law)
  kTheorem1,  ///< the adaptive law (18): V1, (28)
  kTheorem2,  ///< the learning law (20): V2, (36)
  kTheorem3,  ///< the network law (21): V3, (40)
};

/// What a law is built from besides its own keys: the controller's period and start, the rig's
/// intention, and the variants of the laws (the ĉ_h sign, the robust terms).
struct LawContext {
  double period = 1e-3;       ///< the controller period dt [s]
  IntentionEstimate initial;  ///< x̂_h(0) = the start position; ĉ_h = k̂1 = k̂2 = 0
  /// The period of the rig's periodic intention [s] (> 0): what learning.period = 0 means.
  double intention_period = 0.0;
  /// How the rig derives it, for messages ("2 pi/intention.omega with intention.omega = 1.5708
  /// rad/s", "intention.period = 12.6 s").
  std::string intention_period_source;
  /// The run's intention is periodic (not point-to-point, not a recording): T must be a period.
  bool periodic_intention = false;
  IntentionLawOptions options;                ///< c_h law and robust variants
  const LawParameters* parameters = nullptr;  ///< the values of the laws' keys
};

/// An intention law that moves the rest position (15): its name as `run.controller` takes it, the
/// keys it brings, how it builds its block and checks a config, and the theorem it satisfies.
/// Registered once (IntentionLawRegistry); a user's law is registered the same way
/// (examples/custom_estimator.cc) and is then selectable from a config.
struct IntentionLaw {
  std::string name;  ///< "adaptive"; the key prefix of its keys by convention ("adaptive.gamma")
  std::string help;  ///< "the adaptive law (18)"
  LyapunovTheorem theorem = LyapunovTheorem::kNone;
  /// The key of the adaptation gain γ that the theorem's V divides by ("" = none).
  std::string gamma_key;
  std::vector<LawKey> keys;
  /// Adds the estimator block (named "estimator") and returns its ports; null: no estimator — the
  /// rest position stays at the start (the impedance baseline).
  std::function<EstimatorPorts(systems::DiagramBuilder&, const LawContext&)> build;
  /// Whole-config checks besides the keys' ranges (the learning period against the controller
  /// period and the intention); std::invalid_argument "<key> = <value> is out of range; allowed:
  /// …". May be null.
  std::function<void(const LawContext&)> validate;
  /// The law's memory in values (the learning law: one period of samples), for run budgets; may
  /// be null (a few values).
  std::function<double(const LawContext&)> memory_values;

  bool has_estimator() const { return static_cast<bool>(build); }
};

/// The learning period T of (20) in effect: learning.period, or the intention's period when it is
/// 0.
double EffectiveLearningPeriod(const LawContext& context);

struct RbfNetwork;
/// The network of (21) that the nn.* keys describe: the input scaling, nn.grid levels per input
/// (evenly in [-1, 1]) or nn.bases Gaussians at the origin, the width, ε, the constant basis.
RbfNetwork RbfNetworkOf(const LawParameters& parameters);

}  // namespace forcesync::control
