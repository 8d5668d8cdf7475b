#include "analysis/lyapunov_monitor.h"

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

}  // namespace

LyapunovMonitor::LyapunovMonitor(Function v, Function w, Options options)
    : v_(std::move(v)), w_(std::move(w)), options_(std::move(options)) {
  const std::string what = "LyapunovMonitor '" + options_.name + "': ";
  if (!v_) throw std::invalid_argument(what + "the function V is empty");
  if (!w_) throw std::invalid_argument(what + "the supply rate w is empty");
  if (!(options_.absolute_tolerance >= 0.0) || !std::isfinite(options_.absolute_tolerance))
    throw std::invalid_argument(what + "absolute_tolerance = " + Num(options_.absolute_tolerance) +
                                " must be finite and ≥ 0");
  if (!(options_.relative_tolerance >= 0.0) || !std::isfinite(options_.relative_tolerance))
    throw std::invalid_argument(what + "relative_tolerance = " + Num(options_.relative_tolerance) +
                                " must be finite and ≥ 0");
  if (options_.decimation < 1)
    throw std::invalid_argument(what + "decimation = " + std::to_string(options_.decimation) +
                                " must be ≥ 1");
  if (options_.max_samples < 2)
    throw std::invalid_argument(what + "max_samples = " + std::to_string(options_.max_samples) +
                                " must be ≥ 2");
  times_.reserve(static_cast<size_t>(options_.max_samples));
  values_.reserve(static_cast<size_t>(options_.max_samples));
  Reset();
}

void LyapunovMonitor::Reset() {
  decimation_ = options_.decimation;
  calls_ = 0;
  t0_ = v0_ = t_last_ = v_last_ = w_last_ = 0.0;
  supply_integral_ = abs_supply_integral_ = 0.0;
  margin_last_ = std::numeric_limits<double>::infinity();
  violations_ = 0;
  worst_margin_ = std::numeric_limits<double>::infinity();
  worst_margin_time_ = std::numeric_limits<double>::infinity();
  first_violation_time_ = std::numeric_limits<double>::infinity();
  times_.clear();
  values_.clear();
  stopped_ = false;
  stop_reason_.clear();
}

void LyapunovMonitor::Prime(const systems::Context& context) {
  Reset();
  context.EvalOutputs();
  (void)(*this)(context);
}

void LyapunovMonitor::AttachTo(systems::Simulator& simulator) {
  Prime(simulator.context());
  simulator.AddMonitor(AsMonitor());
}

systems::Monitor LyapunovMonitor::AsMonitor() {
  return [this](const systems::Context& context) { return (*this)(context); };
}

void LyapunovMonitor::Record(double t, double v) {
  const long k = calls_;  // this call's number (0 = the first)
  if (k % decimation_ != 0) return;
  if (times_.size() == static_cast<size_t>(options_.max_samples)) {
    // Keep records 0, 2, 4, … (calls 0, 2d, 4d, …) and double the decimation.
    size_t j = 0;
    for (size_t i = 0; i < times_.size(); i += 2, ++j) {
      times_[j] = times_[i];
      values_[j] = values_[i];
    }
    times_.resize(j);
    values_.resize(j);
    decimation_ *= 2;
    if (k % decimation_ != 0) return;
  }
  times_.push_back(t);
  values_.push_back(v);
}

systems::MonitorDecision LyapunovMonitor::Stop(std::string reason) {
  stopped_ = true;
  stop_reason_ = std::move(reason);
  return systems::MonitorDecision::Stop(stop_reason_);
}

systems::MonitorDecision LyapunovMonitor::operator()(const systems::Context& context) {
  if (stopped_) return systems::MonitorDecision::Stop(stop_reason_);
  const double t = context.time();
  const double v = v_(context);
  const double w = w_(context);
  if (!std::isfinite(v) || !std::isfinite(w))
    return Stop("Lyapunov monitor '" + options_.name + "': " + (std::isfinite(v) ? "w" : "V") +
                " is not finite at t = " + Num(t) + " s");
  if (calls_ == 0) {
    t0_ = t_last_ = t;
    v0_ = v_last_ = v;
    w_last_ = w;
    Record(t, v);
    ++calls_;
    return systems::MonitorDecision::Continue();
  }
  if (t < t_last_)
    return Stop("Lyapunov monitor '" + options_.name + "': time went back from " + Num(t_last_) +
                " s to " + Num(t) + " s (call Reset() or Prime() for a new run)");
  const double h = t - t_last_;
  supply_integral_ += 0.5 * h * (w + w_last_);
  abs_supply_integral_ += 0.5 * h * (std::abs(w) + std::abs(w_last_));
  const double tolerance = options_.absolute_tolerance +
                           options_.relative_tolerance * (std::abs(v0_) + abs_supply_integral_);
  const double margin = supply_integral_ + tolerance - (v - v0_);
  t_last_ = t;
  v_last_ = v;
  w_last_ = w;
  margin_last_ = margin;
  Record(t, v);
  ++calls_;
  if (margin < worst_margin_) {
    worst_margin_ = margin;
    worst_margin_time_ = t;
  }
  if (margin < 0.0) {
    if (violations_ == 0) first_violation_time_ = t;
    ++violations_;
    if (options_.on_violation == OnViolation::kStop)
      return Stop("Lyapunov monitor '" + options_.name + "': dissipation violated at t = " +
                  Num(t) + " s: V(t) − V(t0) = " + Num(v - v0_) + " > ∫ w dt + tol = " +
                  Num(supply_integral_ + tolerance) + " (t0 = " + Num(t0_) + " s)");
  }
  return systems::MonitorDecision::Continue();
}

std::string LyapunovMonitor::Summary() const {
  std::ostringstream s;
  s.precision(6);
  s << "Lyapunov monitor '" << options_.name << "': " << (ok() ? "no violation" : "VIOLATED")
    << " over [" << t0_ << ", " << t_last_ << "] s, " << calls_ << " calls, " << violations_
    << " violations, worst margin " << worst_margin_;
  if (std::isfinite(worst_margin_time_)) s << " at t = " << worst_margin_time_ << " s";
  if (violations_ > 0) s << ", first violation at t = " << first_violation_time_ << " s";
  return s.str();
}

}  // namespace forcesync::analysis
