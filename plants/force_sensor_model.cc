#include "plants/force_sensor_model.h"

#include <cmath>
#include <numbers>

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// A uniform double in (0, 1) from 53 random bits.
double Uniform(std::uint64_t bits) {
  return (static_cast<double>(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

}  // namespace

double ForceSensorModel::StandardNormal(std::uint64_t seed, std::int64_t k) {
  const std::uint64_t base = SplitMix64(seed ^ SplitMix64(static_cast<std::uint64_t>(k)));
  const double u1 = Uniform(SplitMix64(base));
  const double u2 = Uniform(SplitMix64(base + 1));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

ForceSensorModel::ForceSensorModel(std::string name, const ForceSensorSettings& s)
    : LeafSystem(std::move(name)), seed_(s.seed), period_(s.period) {
  const std::string who = "ForceSensorModel '" + this->name() + "': ";
  systems::CheckPositive(who + "period [s]", s.period);
  systems::CheckParameterRange(who + "bias", s.bias, -1e300, 1e300);
  systems::CheckNonNegative(who + "noise_stddev", s.noise_stddev);
  bias_ = DeclareNumericParameter("bias", s.bias, -1e300, 1e300, "N");
  noise_ = DeclareNumericParameter("noise_stddev", s.noise_stddev, 0.0, 1e300, "N");
  f_ = DeclareInputPort<double>("f");
  DeclareCache(Eigen::VectorXd::Zero(1));
  DeclarePeriodicDiscreteUpdate(s.period, 0.0, &ForceSensorModel::Sample);
  measured_ = DeclareOutputPort<double>("f_measured", &ForceSensorModel::CalcMeasured,
                                        Feedthrough::None().TimeInvariant());
}

void ForceSensorModel::Sample(const Context& c, std::span<double>) const {
  double v = EvalInput(c, f_) + parameter(c, bias_);
  const double sigma = parameter(c, noise_);
  if (sigma > 0.0) v += sigma * StandardNormal(seed_, std::llround(c.time() / period_));
  mutable_cache(c)[0] = v;
}

void ForceSensorModel::CalcMeasured(const Context& c, double* y) const { *y = cache(c)[0]; }

}  // namespace forcesync::plants
