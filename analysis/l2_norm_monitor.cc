#include "analysis/l2_norm_monitor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "systems/simulation/simulator.h"

namespace forcesync::analysis {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void CheckBound(const std::string& name, double bound) {
  if (!(bound > 0.0))
    throw std::invalid_argument("L2NormMonitor on '" + name + "': bound = " + Num(bound) +
                                " must be > 0 (or L2NormMonitor::kNoBound)");
}

}  // namespace

L2NormMonitor::L2NormMonitor(const systems::OutputPort<double>& port, double bound)
    : L2NormMonitor(port.base(), &L2NormMonitor::Square, bound) {}

L2NormMonitor::L2NormMonitor(const systems::OutputPortBase& port, SquareFunction square,
                             double bound)
    : name_(port.FullName()), port_(&port), square_(square), bound_(bound) {
  CheckBound(name_, bound);
}

L2NormMonitor::L2NormMonitor(std::string name,
                             std::function<double(const systems::Context&)> signal, double bound)
    : name_(std::move(name)), signal_(std::move(signal)), bound_(bound) {
  if (!signal_) throw std::invalid_argument("L2NormMonitor on '" + name_ + "': empty signal");
  CheckBound(name_, bound);
}

double L2NormMonitor::Square(const systems::AbstractValue& v) {
  const double s = static_cast<const systems::Value<double>&>(v).value;
  return s * s;
}

double L2NormMonitor::SampleSquare(const systems::Context& context) {
  if (signal_) {
    const double s = signal_(context);
    return s * s;
  }
  if (&context != bound_context_) {
    value_ = &context.OutputValue(*port_);
    bound_context_ = &context;
  }
  return square_(*value_);
}

double L2NormMonitor::norm() const { return std::sqrt(integral_); }

void L2NormMonitor::Reset() {
  bound_context_ = nullptr;
  value_ = nullptr;
  integral_ = 0.0;
  t0_ = t_last_ = s2_last_ = 0.0;
  samples_ = 0;
  exceeded_ = false;
  exceeded_time_ = std::numeric_limits<double>::infinity();
  stopped_ = false;
  stop_reason_.clear();
}

void L2NormMonitor::Prime(const systems::Context& context) {
  Reset();
  context.EvalOutputs();
  t0_ = t_last_ = context.time();
  s2_last_ = SampleSquare(context);
  samples_ = 1;
}

void L2NormMonitor::AttachTo(systems::Simulator& simulator) {
  Prime(simulator.context());
  simulator.AddMonitor(AsMonitor());
}

systems::Monitor L2NormMonitor::AsMonitor() {
  return [this](const systems::Context& context) { return (*this)(context); };
}

systems::MonitorDecision L2NormMonitor::Stop(std::string reason) {
  stopped_ = true;
  stop_reason_ = std::move(reason);
  return systems::MonitorDecision::Stop(stop_reason_);
}

systems::MonitorDecision L2NormMonitor::operator()(const systems::Context& context) {
  if (stopped_) return systems::MonitorDecision::Stop(stop_reason_);
  const double t = context.time();
  const double s2 = SampleSquare(context);
  if (!std::isfinite(s2))
    return Stop("L2 norm monitor on '" + name_ + "': the signal is not finite at t = " + Num(t) +
                " s");
  if (samples_ == 0) {
    t0_ = t_last_ = t;
    s2_last_ = s2;
    samples_ = 1;
    return systems::MonitorDecision::Continue();
  }
  if (t < t_last_)
    return Stop("L2 norm monitor on '" + name_ + "': time went back from " + Num(t_last_) +
                " s to " + Num(t) + " s (call Reset() or Prime() for a new run)");
  integral_ += 0.5 * (t - t_last_) * (s2 + s2_last_);
  t_last_ = t;
  s2_last_ = s2;
  ++samples_;
  if (integral_ > bound_) {
    exceeded_ = true;
    exceeded_time_ = t;
    return Stop("L2 norm monitor on '" + name_ + "': ∫ s² dt = " + Num(integral_) + " over [" +
                Num(t0_) + ", " + Num(t) + "] s exceeds the bound " + Num(bound_));
  }
  return systems::MonitorDecision::Continue();
}

}  // namespace forcesync::analysis
