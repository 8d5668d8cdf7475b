// The paper's intention laws as registrations of IntentionLawRegistry: the impedance baseline,
// the adaptive law (18), the learning law (20) and the RBF-network law (21), each with the keys it
// brings. The defaults are the arm's (Section 5.1); each rig sets its own over them.

#include <cmath>
#include <stdexcept>

#include "config/value_text.h"
#include "control/adaptive_estimator.h"
#include "control/intention_law_registry.h"
#include "control/learning_estimator.h"
#include "control/rbf_estimator.h"
#include "systems/framework/diagram_builder.h"

namespace forcesync::control {

double EffectiveLearningPeriod(const LawContext& c) {
  const double T = c.parameters->Number("learning.period");
  return T > 0 ? T : c.intention_period;
}

namespace {

using config::FormatNumber;
using config::Require;

/// The most samples the learning law's memory (one period, T/dt) may hold.
constexpr double kMaxLearningSamples = 1e6;

LearningSeed SeedOf(const std::string& name) {
  if (name == "constant") return LearningSeed::kConstant;
  if (name == "zero") return LearningSeed::kZero;
  return LearningSeed::kImpedance;
}

void ValidateLearning(const LawContext& c) {
  const double learning_period = c.parameters->Number("learning.period");
  const double T = EffectiveLearningPeriod(c);
  const double dt = c.period;
  // Where T comes from, for a message that names every key behind the value.
  const std::string source =
      learning_period > 0
          ? std::string()
          : "; learning.period = 0, so T = the intention's period, " + c.intention_period_source;
  // The learning memory holds one period of samples: bounded like every other allocation.
  const double periods = T / dt;
  Require(periods <= kMaxLearningSamples, "learning.period", T,
          "at most " + FormatNumber(kMaxLearningSamples) +
              " samples of learning memory, i.e. <= " + FormatNumber(kMaxLearningSamples * dt) +
              " s at controller.period = " + FormatNumber(dt) + " s" + source);
  Require(std::abs(periods - std::round(periods)) < 1e-9 * periods && periods >= 1,
          "learning.period", T,
          "a whole number of controller periods (controller.period = " + FormatNumber(dt) + " s)" +
              source +
              (learning_period > 0 || periods < 1
                   ? std::string()
                   : "; set learning.period = " + FormatNumber(std::round(periods) * dt) +
                         " explicitly"));
  if (learning_period > 0 && c.periodic_intention) {
    // Law (20) learns x_h one period back: T must be a period of the intention. T is a whole
    // number of ticks, the intention's period need not be: half a tick of mismatch is exact.
    const double k = std::max(1.0, std::round(learning_period / c.intention_period));
    Require(std::abs(learning_period - k * c.intention_period) <= 0.5 * dt, "learning.period",
            learning_period,
            "0 (the intention's period) or a whole multiple of the intention's period, " +
                c.intention_period_source + ", within half a controller period");
  }
}

}  // namespace

RbfNetwork RbfNetworkOf(const LawParameters& p) {
  RbfNetwork n;
  n.scaling.f_scale = p.Number("nn.f_scale");
  n.scaling.x_center = p.Number("nn.x_center");
  n.scaling.x_scale = p.Number("nn.x_scale");
  n.scaling.xdot_scale = p.Number("nn.xdot_scale");
  n.epsilon = p.Number("nn.epsilon");
  n.constant_basis = p.Flag("nn.constant_basis");
  const long grid = p.Whole("nn.grid");
  if (grid > 0) {
    std::vector<double> levels(static_cast<size_t>(grid), 0.0);
    for (long i = 0; i < grid && grid > 1; ++i)
      levels[static_cast<size_t>(i)] = -1.0 + 2.0 * static_cast<double>(i) / (grid - 1);
    n.grid_levels = {levels, levels, levels};
  } else {
    n.centres.assign(static_cast<size_t>(p.Whole("nn.bases")), Eigen::Vector3d::Zero());
  }
  n.widths = {p.Number("nn.width")};
  return n;
}

void RegisterBuiltInLaws(IntentionLawRegistry& registry) {
  using config::AnyFinite;
  using config::NonNegative;
  using config::Positive;

  IntentionLaw impedance;
  impedance.name = "impedance";
  impedance.help = "damping control: the rest position stays at the start (the baseline)";
  registry.Register(std::move(impedance));

  IntentionLaw adaptive;
  adaptive.name = "adaptive";
  adaptive.help = "the adaptive law (18): rest position (15)-(16) with x_h estimated by (18)";
  adaptive.theorem = LyapunovTheorem::kTheorem1;
  adaptive.gamma_key = "adaptive.gamma";
  adaptive.keys = {
      LawKey::Number("adaptive.gamma", "adaptation gain gamma of (18)", 0.01, Positive())};
  adaptive.build = [](systems::DiagramBuilder& b, const LawContext& c) {
    return PortsOf(*b.AddSystem<AdaptiveEstimator>(
        "estimator", c.parameters->Number("adaptive.gamma"), c.initial, c.period, c.options));
  };
  registry.Register(std::move(adaptive));

  IntentionLaw learning;
  learning.name = "learning";
  learning.help = "the learning law (20): x_h learned one period T back";
  learning.theorem = LyapunovTheorem::kTheorem2;
  learning.gamma_key = "learning.gamma";
  learning.keys = {
      LawKey::Number("learning.gamma", "learning gain gamma of (20)", 0.01, Positive()),
      LawKey::Number("learning.period",
                     "learning period T [s]; 0 = the intention's period; a whole number of "
                     "controller.period",
                     0.0, NonNegative("s")),
      LawKey::Choice("learning.seed", "first-period seed of the learning memory",
                     {"impedance", "constant", "zero"}, "impedance")};
  learning.build = [](systems::DiagramBuilder& b, const LawContext& c) {
    auto* e = b.AddSystem<LearningEstimator>(
        "estimator", c.parameters->Number("learning.gamma"), EffectiveLearningPeriod(c), c.initial,
        SeedOf(c.parameters->Text("learning.seed")), c.period, c.options);
    EstimatorPorts ports = PortsOf(*e);
    ports.filtered_force = &e->get_filtered_force_input();
    return ports;
  };
  learning.validate = ValidateLearning;
  learning.memory_values = [](const LawContext& c) {
    return std::round(EffectiveLearningPeriod(c) / c.period);
  };
  registry.Register(std::move(learning));

  IntentionLaw nn;
  nn.name = "nn";
  nn.help = "the RBF-network law (21): x_h approximated by Gaussians of [f, x, xdot]";
  nn.theorem = LyapunovTheorem::kTheorem3;
  nn.gamma_key = "nn.gamma";
  LawKey bases = LawKey::Whole("nn.bases", "number p of Gaussians centred at the origin", 10, 1,
                               RbfEstimator::kMaxBases);
  bases.condition = "nn.grid = 0";
  bases.applies = [](const LawParameters& p) { return p.Whole("nn.grid") == 0; };
  nn.keys = {
      LawKey::Number("nn.gamma", "network gain gamma of (21)", 0.01, Positive()),
      LawKey::Whole("nn.grid",
                    "Gaussians on a grid of this many levels per input, evenly in [-1, 1] (3: "
                    "the recipe's 27); 0 = nn.bases Gaussians at the origin",
                    3, 0, 10),
      bases,
      LawKey::Number("nn.width", "width eta of every Gaussian (scaled input units)", 2.0,
                     Positive()),
      LawKey::Number("nn.f_scale", "network input scale of f [{force}]", 5.0, Positive("{force}")),
      LawKey::Number("nn.x_center", "network input centre of x [{position}]", 0.2,
                     AnyFinite("{position}")),
      LawKey::Number("nn.x_scale", "network input scale of x [{position}]", 0.1,
                     Positive("{position}")),
      LawKey::Number("nn.xdot_scale", "network input scale of xdot [{velocity}]", 0.5,
                     Positive("{velocity}")),
      LawKey::Number("nn.epsilon", "robust term epsilon of (21) [{position}]", 1e-4,
                     NonNegative("{position}")),
      LawKey::Flag("nn.constant_basis", "add the constant basis s_0 = 1", true)};
  nn.build = [](systems::DiagramBuilder& b, const LawContext& c) {
    return PortsOf(*b.AddSystem<RbfEstimator>("estimator", c.parameters->Number("nn.gamma"),
                                              RbfNetworkOf(*c.parameters), c.initial, c.period,
                                              c.options));
  };
  nn.memory_values = [](const LawContext& c) {
    const long grid = c.parameters->Whole("nn.grid");
    return grid > 0 ? static_cast<double>(grid * grid * grid)
                    : static_cast<double>(c.parameters->Whole("nn.bases"));
  };
  registry.Register(std::move(nn));
}

}  // namespace forcesync::control
