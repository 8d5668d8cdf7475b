#include "plants/epos2_current_regulator.h"

#include <Eigen/Core>
#include <algorithm>
#include <limits>

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

namespace {
constexpr double kMax = 1e12;
}  // namespace

Epos2CurrentRegulatorSettings Epos2CurrentRegulatorSettings::Tuned(
    const GearedMotorParameters& motor, double bandwidth_rad_s, double supply_voltage) {
  systems::CheckPositive("Epos2CurrentRegulatorSettings::Tuned: bandwidth [rad/s]",
                         bandwidth_rad_s);
  systems::CheckPositive("Epos2CurrentRegulatorSettings::Tuned: supply voltage [V]",
                         supply_voltage);
  motor.Validate("Epos2CurrentRegulatorSettings::Tuned: motor: ");
  Epos2CurrentRegulatorSettings s;
  s.kp = motor.inductance * bandwidth_rad_s;
  s.ki = motor.resistance * bandwidth_rad_s;
  s.max_voltage = 0.9 * supply_voltage;
  return s;
}

Epos2CurrentRegulator::Epos2CurrentRegulator(std::string name,
                                             const Epos2CurrentRegulatorSettings& s)
    : LeafSystem(std::move(name)), period_(s.period) {
  const std::string who = "Epos2CurrentRegulator '" + this->name() + "': ";
  systems::CheckPositive(who + "period [s]", s.period);
  systems::CheckNonNegative(who + "kp [V/A]", s.kp);
  systems::CheckNonNegative(who + "ki [V/(A s)]", s.ki);
  systems::CheckPositive(who + "max_voltage [V]", s.max_voltage);
  kp_ = DeclareNumericParameter("kp", s.kp, 0.0, kMax, "V/A");
  ki_ = DeclareNumericParameter("ki", s.ki, 0.0, kMax, "V/(A s)");
  max_voltage_ = DeclareNumericParameter("max_voltage", s.max_voltage,
                                         std::numeric_limits<double>::min(), kMax, "V");
  demand_ = DeclareInputPort<double>("current_demand");
  current_ = DeclareInputPort<double>("current");
  DeclareDiscreteState(Eigen::VectorXd::Zero(1), {"integral"});
  DeclareCache(Eigen::VectorXd::Zero(1));
  DeclarePeriodicDiscreteUpdate(period_, 0.0, &Epos2CurrentRegulator::Update);
  voltage_ = DeclareOutputPort<double>("voltage", &Epos2CurrentRegulator::CalcVoltage,
                                       Feedthrough::None().TimeInvariant());
}

void Epos2CurrentRegulator::Update(const Context& c, std::span<double> s) const {
  const double e = EvalInput(c, demand_) - EvalInput(c, current_);
  const double u_max = parameter(c, max_voltage_);
  const double v = parameter(c, kp_) * e + parameter(c, ki_) * s[0];
  const bool saturated = v > u_max || v < -u_max;
  mutable_cache(c)[0] = std::clamp(v, -u_max, u_max);
  if (!saturated || v * e < 0.0) s[0] += period_ * e;
}

void Epos2CurrentRegulator::CalcVoltage(const Context& c, double* u) const { *u = cache(c)[0]; }

}  // namespace forcesync::plants
