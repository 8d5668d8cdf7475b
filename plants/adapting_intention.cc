#include "plants/adapting_intention.h"

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

AdaptingIntention::AdaptingIntention(std::string name, double rate, int axis)
    : LeafSystem(std::move(name)), axis_(axis) {
  const std::string who = "AdaptingIntention '" + this->name() + "': ";
  systems::CheckParameterRange(who + "rate [1/s]", rate, 0.0, 1e12);
  systems::CheckParameterRange(who + "axis", axis, 0, 1);
  rate_ = DeclareNumericParameter("rate", rate, 0.0, 1e12, "1/s");
  nominal_ = DeclareInputPort<double>("nominal");
  tip_ = DeclareInputPort<Eigen::Vector2d>("tip_position");
  DeclareContinuousState(Eigen::VectorXd::Zero(1), {"a"});
  x_h_ = DeclareOutputPort<double>("x_h", &AdaptingIntention::CalcIntention,
                                   Feedthrough::On({nominal_.index()}));
}

void AdaptingIntention::CalcIntention(const Context& c, double* x_h) const {
  *x_h = EvalInput(c, nominal_) + continuous_state(c)[0];
}

void AdaptingIntention::DoCalcTimeDerivatives(const Context& c, std::span<double> d) const {
  const double x_h = EvalInput(c, nominal_) + continuous_state(c)[0];
  d[0] = parameter(c, rate_) * (EvalInput(c, tip_)[axis_] - x_h);
}

}  // namespace forcesync::plants
