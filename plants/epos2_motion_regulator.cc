#include "plants/epos2_motion_regulator.h"

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

namespace {

constexpr double kMax = 1e12;
// State layout (kDemandKind only with a demand_kind input).
constexpr int kIntegral = 0, kPreviousError = 1, kPreviousSetpoint = 2, kSetpointBefore = 3,
              kHistory = 4, kDemandKind = 5;

}  // namespace

Epos2MotionRegulatorSettings Epos2MotionRegulatorSettings::Tuned(double J, double b, double K,
                                                                 double w_p, double w_v,
                                                                 double current_limit) {
  const std::string who = "Epos2MotionRegulatorSettings::Tuned: ";
  systems::CheckPositive(who + "inertia [kg m^2]", J);
  systems::CheckNonNegative(who + "viscous friction [N m s/rad]", b);
  systems::CheckPositive(who + "torque per ampere [N m/A]", K);
  systems::CheckPositive(who + "position bandwidth [rad/s]", w_p);
  systems::CheckPositive(who + "velocity bandwidth [rad/s]", w_v);
  systems::CheckPositive(who + "current limit [A]", current_limit);
  Epos2MotionRegulatorSettings s;
  s.position_kd = std::max(0.0, (3.0 * w_p * J - b) / K);
  s.position_kp = 3.0 * w_p * w_p * J / K;
  s.position_ki = w_p * w_p * w_p * J / K;
  s.velocity_kp = std::max(0.0, (2.0 * w_v * J - b) / K);
  s.velocity_ki = w_v * w_v * J / K;
  s.velocity_feedforward = b / K;
  s.acceleration_feedforward = J / K;
  s.current_limit = current_limit;
  return s;
}

Epos2MotionRegulator::Epos2MotionRegulator(std::string name, const Epos2MotionRegulatorSettings& s)
    : LeafSystem(std::move(name)), mode_(s.mode), period_(s.period) {
  const std::string who = "Epos2MotionRegulator '" + this->name() + "': ";
  if (s.mode == hardware::epos2::Epos2Mode::kProfilePosition && !s.demand_kind_input)
    throw systems::ParameterError(who +
                                  "mode = " + std::string(hardware::epos2::Epos2ModeName(s.mode)) +
                                  " is not modelled; allowed: position, velocity, current");
  systems::CheckPositive(who + "period [s]", s.period);
  systems::CheckNonNegative(who + "offset [s]", s.offset);
  if (!(s.offset < s.period))
    throw systems::ParameterError(
        who + "offset [s] = " + std::to_string(s.offset) +
        " is out of range; allowed: [0, period = " + std::to_string(s.period) + ")");
  auto gain = [&](const char* key, const char* unit, double v) {
    systems::CheckNonNegative(who + key + " [" + unit + "]", v);
    return DeclareNumericParameter(key, v, 0.0, kMax, unit);
  };
  kp_ = gain("position_kp", "A/rad", s.position_kp);
  ki_ = gain("position_ki", "A/(rad s)", s.position_ki);
  kd_ = gain("position_kd", "A s/rad", s.position_kd);
  kpv_ = gain("velocity_kp", "A s/rad", s.velocity_kp);
  kiv_ = gain("velocity_ki", "A/rad", s.velocity_ki);
  kw_ = gain("velocity_feedforward", "A s/rad", s.velocity_feedforward);
  ka_ = gain("acceleration_feedforward", "A s^2/rad", s.acceleration_feedforward);
  systems::CheckPositive(who + "current_limit [A]", s.current_limit);
  limit_ = DeclareNumericParameter("current_limit", s.current_limit,
                                   std::numeric_limits<double>::min(), kMax, "A");
  setpoint_ = DeclareInputPort<double>("setpoint");
  angle_ = DeclareInputPort<double>("angle");
  velocity_ = DeclareInputPort<double>("angular_velocity");
  if (!s.demand_kind_input) {
    DeclareDiscreteState(
        Eigen::VectorXd::Zero(5),
        {"integral", "previous_error", "previous_setpoint", "setpoint_before_previous", "history"});
  } else {
    kind_ = DeclareInputPort<Epos2DemandKind>("demand_kind", Epos2DemandKind::kPowerOff);
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(6);
    x0[kDemandKind] = -1.0;  // no tick yet: the first one starts from zero whatever its kind
    DeclareDiscreteState(x0, {"integral", "previous_error", "previous_setpoint",
                              "setpoint_before_previous", "history", "demand_kind"});
  }
  DeclareCache(Eigen::VectorXd::Zero(1));
  DeclarePeriodicDiscreteUpdate(period_, s.offset, &Epos2MotionRegulator::Update);
  demand_ = DeclareOutputPort<double>(
      "current_demand", &Epos2MotionRegulator::CalcCurrentDemand,
      s.demand_kind_input ? Feedthrough::On({setpoint_.index(), kind_.index()}).TimeInvariant()
                          : Feedthrough::None().TimeInvariant());
}

void Epos2MotionRegulator::Update(const Context& c, std::span<double> s) const {
  hardware::epos2::Epos2Mode mode = mode_;
  if (kind_.valid()) {
    const Epos2DemandKind kind = EvalInput(c, kind_);
    const double code = static_cast<double>(static_cast<int>(kind));
    if (s[kDemandKind] != code) {
      for (int i : {kIntegral, kPreviousError, kPreviousSetpoint, kSetpointBefore, kHistory})
        s[i] = 0.0;
      s[kDemandKind] = code;
    }
    switch (kind) {
      case Epos2DemandKind::kPosition:
        mode = hardware::epos2::Epos2Mode::kPosition;
        break;
      case Epos2DemandKind::kVelocity:
        mode = hardware::epos2::Epos2Mode::kVelocity;
        break;
      case Epos2DemandKind::kCurrent:
        mode = hardware::epos2::Epos2Mode::kCurrent;
        break;
      default:  // power off (and any code that is not a kind): the regulator idles
        mutable_cache(c)[0] = 0.0;
        return;
    }
  }
  const double T = period_;
  const double sp = EvalInput(c, setpoint_);
  const int history = static_cast<int>(s[kHistory]);
  // The setpoint's rate of change as the drive sees it: backward differences of the stream.
  const double sp_rate = history >= 1 ? (sp - s[kPreviousSetpoint]) / T : 0.0;
  const double sp_accel =
      history >= 2 ? (sp - 2.0 * s[kPreviousSetpoint] + s[kSetpointBefore]) / (T * T) : 0.0;
  double demand = 0.0, error = 0.0;
  bool integrates = false;
  switch (mode) {
    case hardware::epos2::Epos2Mode::kPosition: {
      error = sp - EvalInput(c, angle_);
      const double error_rate = history >= 1 ? (error - s[kPreviousError]) / T : 0.0;
      demand = parameter(c, kp_) * error + parameter(c, ki_) * s[kIntegral] +
               parameter(c, kd_) * error_rate + parameter(c, kw_) * sp_rate +
               parameter(c, ka_) * sp_accel;
      integrates = true;
      break;
    }
    case hardware::epos2::Epos2Mode::kVelocity:
      error = sp - EvalInput(c, velocity_);
      demand = parameter(c, kpv_) * error + parameter(c, kiv_) * s[kIntegral] +
               parameter(c, kw_) * sp + parameter(c, ka_) * sp_rate;
      integrates = true;
      break;
    case hardware::epos2::Epos2Mode::kCurrent:
      demand = sp;
      break;
    case hardware::epos2::Epos2Mode::kProfilePosition:  // refused by the constructor
      break;
  }
  const double limit = parameter(c, limit_);
  const bool saturated = demand > limit || demand < -limit;
  mutable_cache(c)[0] = std::clamp(demand, -limit, limit);
  if (integrates && (!saturated || demand * error < 0.0)) s[kIntegral] += T * error;
  s[kPreviousError] = error;
  s[kSetpointBefore] = s[kPreviousSetpoint];
  s[kPreviousSetpoint] = sp;
  s[kHistory] = std::min(history + 1, 2);
}

void Epos2MotionRegulator::CalcCurrentDemand(const Context& c, double* i_d) const {
  if (kind_.valid()) {
    const Epos2DemandKind kind = EvalInput(c, kind_);
    if (kind == Epos2DemandKind::kCurrent) {
      const double limit = parameter(c, limit_);
      *i_d = std::clamp(EvalInput(c, setpoint_), -limit, limit);
      return;
    }
    if (kind != Epos2DemandKind::kPosition && kind != Epos2DemandKind::kVelocity) {
      *i_d = 0.0;
      return;
    }
  }
  *i_d = cache(c)[0];
}

}  // namespace forcesync::plants
