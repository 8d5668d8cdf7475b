#include "systems/primitives/command_latency.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "systems/framework/framework_error.h"

namespace forcesync::primitives {
namespace {

/// SplitMix64 (Steele, Lea, Flood 2014): a counter-based generator, so that U_k depends on
/// (seed, k) only.
std::uint64_t Mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Uniform(std::uint64_t seed, long k) {
  const std::uint64_t bits = Mix(Mix(seed) ^ static_cast<std::uint64_t>(k));
  return static_cast<double>(bits >> 11) * 0x1.0p-53;  // [0, 1)
}

}  // namespace

CommandLatency::CommandLatency(std::string name, double period, double clock, double latency,
                               double jitter, std::uint64_t seed, double initial)
    : LeafSystem(std::move(name)),
      period_(period),
      clock_(clock),
      latency_(latency),
      jitter_(jitter),
      seed_(seed) {
  const std::string who = "CommandLatency '" + this->name() + "': ";
  systems::CheckNonNegative(who + "latency [s]", latency);
  systems::CheckNonNegative(who + "jitter [s]", jitter);
  Init(initial);
}

CommandLatency::CommandLatency(std::string name, double period, double clock,
                               std::vector<double> sequence, double initial)
    : LeafSystem(std::move(name)), period_(period), clock_(clock), sequence_(std::move(sequence)) {
  const std::string who = "CommandLatency '" + this->name() + "': ";
  if (sequence_.empty())
    throw systems::ParameterError(who + "the latency sequence is empty; give at least one value");
  for (size_t i = 0; i < sequence_.size(); ++i)
    systems::CheckNonNegative(who + "latency sequence[" + std::to_string(i) + "] [s]",
                              sequence_[i]);
  Init(initial);
}

void CommandLatency::Init(double initial) {
  const std::string who = "CommandLatency '" + this->name() + "': ";
  systems::CheckPositive(who + "period [s]", period_);
  systems::CheckPositive(who + "clock [s]", clock_);
  const double ratio = period_ / clock_;
  if (clock_ > period_ || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    std::ostringstream s;
    s << who << "clock = " << clock_ << " s is not allowed; the period " << period_
      << " s must be a whole multiple of it";
    throw systems::ParameterError(s.str());
  }
  steps_per_tick_ = static_cast<int>(std::lround(ratio));
  if (!std::isfinite(initial)) throw systems::ParameterError(who + "initial is not finite");
  u_ = DeclareInputPort<double>("u");
  DeclareDiscreteState(Eigen::VectorXd::Constant(1, initial), {"applied"});
  DeclarePeriodicDiscreteUpdate(clock_, 0.0, &CommandLatency::Update);
  y_ = DeclareOutputPort<double>(
      "y", [this](const systems::Context& c, double* y) { *y = discrete_state(c)[0]; },
      systems::Feedthrough::None().TimeInvariant());
}

int CommandLatency::StepsOfTick(long k) const {
  const double latency =
      sequence_.empty() ? latency_ + jitter_ * (2.0 * Uniform(seed_, k) - 1.0)
                        : sequence_[static_cast<size_t>(k % static_cast<long>(sequence_.size()))];
  // Up to the clock (a command is taken at the first clock step at or after it), within the tick.
  const long steps = static_cast<long>(std::ceil(latency / clock_ - 1e-9));
  return static_cast<int>(std::clamp<long>(steps, 0, steps_per_tick_ - 1));
}

void CommandLatency::Update(const systems::Context& c, std::span<double> applied) const {
  const long step = std::lround(c.time() / clock_);
  const long k = step / steps_per_tick_;
  if (step - k * steps_per_tick_ == StepsOfTick(k)) applied[0] = EvalInput(c, u_);
}

}  // namespace forcesync::primitives
