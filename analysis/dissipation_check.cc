#include "analysis/dissipation_check.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace forcesync::analysis {
namespace {

void Require(bool ok, const std::string& who, const char* option, double value,
             const char* allowed) {
  if (ok) return;
  std::ostringstream s;
  s << "DissipationCheck '" << who << "': " << option << " = " << value
    << " is out of range; allowed: " << allowed;
  throw std::invalid_argument(s.str());
}

}  // namespace

DissipationCheck::DissipationCheck(Options options) : options_(std::move(options)) {
  const Options& o = options_;
  Require(std::isfinite(o.absolute_tolerance) && o.absolute_tolerance >= 0, o.name,
          "absolute_tolerance", o.absolute_tolerance, "finite, >= 0");
  Require(std::isfinite(o.relative_tolerance) && o.relative_tolerance >= 0, o.name,
          "relative_tolerance", o.relative_tolerance, "finite, >= 0");
  Require(!std::isnan(o.start_time) && o.start_time < std::numeric_limits<double>::infinity(),
          o.name, "start_time", o.start_time, "a time or -inf");
  Require(o.decimation >= 1, o.name, "decimation", o.decimation, ">= 1");
  Require(o.max_samples >= 2, o.name, "max_samples", o.max_samples, ">= 2");
  times_.reserve(static_cast<size_t>(o.max_samples));
  values_.reserve(static_cast<size_t>(o.max_samples));
  bounds_.reserve(static_cast<size_t>(o.max_samples));
  Reset();
}

void DissipationCheck::Reset() {
  started_ = false;
  samples_ = 0;
  decimation_ = options_.decimation;
  t0_ = v0_ = t_last_ = v_last_ = 0.0;
  supply_sum_ = abs_supply_sum_ = 0.0;
  intervals_ = violations_ = 0;
  summed_excess_ = required_ = 0.0;
  worst_ = first_ = Interval{};
  cumulative_margin_ = worst_cumulative_margin_ = std::numeric_limits<double>::infinity();
  worst_cumulative_time_ = std::numeric_limits<double>::quiet_NaN();
  times_.clear();
  values_.clear();
  bounds_.clear();
}

void DissipationCheck::Record(double t, double v, double bound) {
  const long k = samples_++;
  if (k % decimation_ != 0) return;
  if (times_.size() == static_cast<size_t>(options_.max_samples)) {
    size_t j = 0;
    for (size_t i = 0; i < times_.size(); i += 2, ++j) {
      times_[j] = times_[i];
      values_[j] = values_[i];
      bounds_[j] = bounds_[i];
    }
    times_.resize(j);
    values_.resize(j);
    bounds_.resize(j);
    decimation_ *= 2;
    if (k % decimation_ != 0) return;
  }
  times_.push_back(t);
  values_.push_back(v);
  bounds_.push_back(bound);
}

void DissipationCheck::Start(double t, double v) {
  Reset();
  started_ = true;
  t0_ = t_last_ = t;
  v0_ = v_last_ = v;
  Record(t, v, v);
}

bool DissipationCheck::Add(double t, double v, double supply, double abs_supply) {
  if (!started_) {
    Start(t, v);
    return true;
  }
  if (t_last_ < options_.start_time) {
    // The interval begins before the checked part of the run: this sample is the new t_0.
    t0_ = t_last_ = t;
    v0_ = v_last_ = v;
    Record(t, v, v);
    return true;
  }
  Interval in{t_last_, t, v_last_, v, supply, 0.0};
  const double dv = v - v_last_;
  // V is evaluated afresh at each sample, so a V that does not move still differs by its round-off
  // (a few ulps of |V|): a tolerance relative to the change alone would call that a violation.
  const double roundoff =
      kRoundoffUlps * std::numeric_limits<double>::epsilon() * (std::abs(v) + std::abs(v_last_));
  const double tol = options_.absolute_tolerance + roundoff +
                     options_.relative_tolerance * (std::abs(dv) + std::abs(abs_supply));
  const bool finite = std::isfinite(v) && std::isfinite(supply);
  in.margin = finite ? supply + tol - dv : -std::numeric_limits<double>::infinity();
  ++intervals_;
  if (finite) {
    summed_excess_ += std::max(0.0, dv - supply);
    required_ += std::abs(supply);
    supply_sum_ += supply;
    abs_supply_sum_ += std::abs(abs_supply);
  }
  if (!(in.margin >= worst_.margin)) worst_ = in;
  const bool broken = !(in.margin >= 0.0);
  if (broken) {
    if (violations_ == 0) first_ = in;
    ++violations_;
  }
  const double cumulative_tol =
      options_.absolute_tolerance + options_.relative_tolerance * (std::abs(v0_) + abs_supply_sum_);
  cumulative_margin_ =
      finite ? supply_sum_ + cumulative_tol - (v - v0_) : -std::numeric_limits<double>::infinity();
  if (!(cumulative_margin_ >= worst_cumulative_margin_)) {
    worst_cumulative_margin_ = cumulative_margin_;
    worst_cumulative_time_ = t;
  }
  t_last_ = t;
  v_last_ = v;
  Record(t, v, v0_ + supply_sum_);
  return !broken;
}

std::string DissipationCheck::Summary() const {
  std::ostringstream s;
  s.precision(6);
  s << "'" << options_.name << "': " << (ok() ? "holds" : "BROKEN") << " on " << intervals_
    << " intervals (" << violations_ << " broken), worst margin " << worst_.margin;
  if (std::isfinite(worst_.t_end)) s << " on [" << worst_.t_begin << ", " << worst_.t_end << "] s";
  s << ", summed excess " << summed_excess_ << " of " << required_ << " required";
  return s.str();
}

}  // namespace forcesync::analysis
