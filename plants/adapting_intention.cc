#include "plants/adapting_intention.h"

namespace forcesync::plants {

using systems::Context;
using systems::Feedthrough;

AdaptingIntention::AdaptingIntention(std::string name, double rate) : LeafSystem(std::move(name)) {
  const std::string who = "AdaptingIntention '" + this->name() + "': ";
  systems::CheckParameterRange(who + "rate [1/s]", rate, 0.0, 1e12);
  rate_ = DeclareNumericParameter("rate", rate, 0.0, 1e12, "1/s");
  nominal_ = DeclareInputPort<double>("nominal");
  position_ = DeclareInputPort<double>("position");
  DeclareContinuousState(Eigen::VectorXd::Zero(1), {"a"});
  x_h_ = DeclareOutputPort<double>("x_h", &AdaptingIntention::CalcIntention,
                                   Feedthrough::On({nominal_.index()}));
}

void AdaptingIntention::CalcIntention(const Context& c, double* x_h) const {
  *x_h = EvalInput(c, nominal_) + continuous_state(c)[0];
}

void AdaptingIntention::DoCalcTimeDerivatives(const Context& c, std::span<double> d) const {
  const double x_h = EvalInput(c, nominal_) + continuous_state(c)[0];
  d[0] = parameter(c, rate_) * (EvalInput(c, position_) - x_h);
}

}  // namespace forcesync::plants
