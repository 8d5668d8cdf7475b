#include "systems/framework/parameter_tuner.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "systems/framework/flat_system.h"
#include "systems/framework/framework_error.h"
#include "systems/framework/leaf_system.h"
#include "systems/framework/schedule.h"

namespace forcesync::systems {
namespace {

std::string Shortest(double v) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return ec == std::errc() ? std::string(buffer, end) : std::to_string(v);
}

}  // namespace

ParameterTuner::ParameterTuner(Context* context, double tick_period)
    : context_(context), tick_period_(tick_period) {
  if (context_ == nullptr) throw std::invalid_argument("ParameterTuner: null context");
  CheckPositive("ParameterTuner: tick period [s]", tick_period);
  infos_ = context_->ParameterInfos();
  targets_.resize(infos_.size());
  for (const FlatSystem::Leaf& leaf : context_->flat().leaves())
    for (int i = 0; i < leaf.p_size; ++i) targets_[leaf.p_begin + i] = {leaf.system, i};
  read_only_.resize(infos_.size());
  values_ = std::make_unique<std::atomic<double>[]>(infos_.size());
  for (size_t i = 0; i < infos_.size(); ++i)
    values_[i].store(context_->parameters()[static_cast<Eigen::Index>(i)],
                     std::memory_order_relaxed);
  ramps_.reserve(infos_.size());
  records_.reserve(kChangeReserve);
}

ParameterTuner::~ParameterTuner() = default;

int ParameterTuner::IndexOf(std::string_view name) const {
  for (size_t i = 0; i < infos_.size(); ++i)
    if (infos_[i].name == name) return static_cast<int>(i);
  return -1;
}

void ParameterTuner::SetReadOnly(std::string_view name, std::string reason) {
  const int index = IndexOf(name);
  if (index < 0)
    throw ParameterError("ParameterTuner::SetReadOnly: no parameter '" + std::string(name) +
                         "' (the context has " + std::to_string(infos_.size()) + " parameters)");
  read_only_[index] = reason.empty() ? "read-only" : std::move(reason);
}

int ParameterTuner::SetReadOnlyPrefix(std::string_view prefix, std::string reason) {
  int marked = 0;
  for (size_t i = 0; i < infos_.size(); ++i)
    if (std::string_view(infos_[i].name).starts_with(prefix)) {
      read_only_[i] = reason.empty() ? "read-only" : reason;
      ++marked;
    }
  return marked;
}

void ParameterTuner::DisableSetting(std::string reason) {
  disabled_reason_ = reason.empty() ? "setting parameters is disabled" : std::move(reason);
  enabled_.store(false, std::memory_order_release);
}

bool ParameterTuner::IsSettable(int index) const {
  return index >= 0 && index < static_cast<int>(infos_.size()) && setting_enabled() &&
         read_only_[index].empty();
}

std::string ParameterTuner::Check(int index, double value) const {
  const ParameterInfo& p = infos_[index];
  if (!setting_enabled()) return "parameter '" + p.name + "' not set: " + disabled_reason_;
  if (!read_only_[index].empty())
    return "parameter '" + p.name + "' is read-only: " + read_only_[index];
  if (!std::isfinite(value) || value < p.lower || value > p.upper)
    return "parameter '" + p.name + "' = " + Shortest(value) + " is out of range; allowed [" +
           Shortest(p.lower) + ", " + Shortest(p.upper) + "]" +
           (p.unit.empty() ? "" : " " + p.unit);
  return {};
}

std::string ParameterTuner::CheckRequest(std::string_view name, double value) const {
  const int index = IndexOf(name);
  if (index < 0)
    return "no parameter '" + std::string(name) + "' (getParameters with no names lists all " +
           std::to_string(infos_.size()) + ")";
  return Check(index, value);
}

void ParameterTuner::Schedule(double time, std::string_view name, double value) {
  if (!std::isfinite(time))
    throw ParameterError("ParameterTuner::Schedule: time " + Shortest(time) +
                         " s is not allowed; it must be finite");
  const std::string why = CheckRequest(name, value);
  if (!why.empty()) throw ParameterError(why);
  const Scheduled s{time, IndexOf(name), value};
  // Keep the list in time order; changes at one time apply in the order they were scheduled.
  const auto at =
      std::upper_bound(scheduled_.begin() + static_cast<long>(next_scheduled_), scheduled_.end(), s,
                       [](const Scheduled& a, const Scheduled& b) { return a.time < b.time; });
  scheduled_.insert(at, s);
}

void ParameterTuner::ScheduleText(std::string_view text) {
  const std::string form = "--set-at '" + std::string(text) +
                           "': expected T:NAME=VALUE (e.g. 1.25:controller/inner.K1=8), T the run "
                           "time [s], NAME a parameter as the run lists it, VALUE a number";
  const size_t colon = text.find(':');
  const size_t eq = text.rfind('=');
  if (colon == std::string_view::npos || eq == std::string_view::npos || eq < colon + 2)
    throw ParameterError(form);
  auto number = [&](std::string_view s, double* out) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
    return !s.empty() && ec == std::errc() && end == s.data() + s.size();
  };
  double time = 0.0, value = 0.0;
  if (!number(text.substr(0, colon), &time) || !number(text.substr(eq + 1), &value))
    throw ParameterError(form);
  Schedule(time, text.substr(colon + 1, eq - colon - 1), value);
}

ParameterRequestResult ParameterTuner::Request(std::string_view name, double value) {
  ParameterRequestResult result;
  result.reason = CheckRequest(name, value);
  if (!result.reason.empty()) return result;
  const int index = IndexOf(name);
  std::lock_guard<std::mutex> lock(producer_mutex_);
  const long head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) >= kRequestCapacity) {
    result.reason = "parameter '" + std::string(name) +
                    "' not set: " + std::to_string(kRequestCapacity) +
                    " changes are already waiting for the next tick; try again";
    return result;
  }
  result.ticket = next_ticket_++;
  ring_[head % kRequestCapacity] = {index, value, result.ticket};
  head_.store(head + 1, std::memory_order_release);
  result.accepted = true;
  return result;
}

void ParameterTuner::Write(int index, double value) {
  const double old = context_->parameters()[index];
  context_->SetParameterAt(index, value);
  values_[index].store(value, std::memory_order_relaxed);
  const Target& target = targets_[index];
  target.block->OnParameterChanged(*context_, target.local_index, old);
}

void ParameterTuner::Start(double t, int index, double value) {
  const double old = context_->parameters()[index];
  // Recorded as it was asked for, even if it changes nothing: the record is what reproduces the
  // run, and it shows that the request arrived.
  records_.push_back({t, index, old, value});
  ramps_.erase(std::remove_if(ramps_.begin(), ramps_.end(),
                              [index](const Ramp& r) { return r.index == index; }),
               ramps_.end());
  const double ramp = infos_[index].ramp_time;
  const int steps =
      ramp > 0.0 ? std::max(1, static_cast<int>(std::lround(ramp / tick_period_))) : 1;
  ramps_.push_back({index, old, value, 0, steps});
}

bool ParameterTuner::ApplyDue(double t) {
  const bool had_work = !ramps_.empty();
  bool started = false;
  while (
      next_scheduled_ < scheduled_.size() &&
      (scheduled_[next_scheduled_].time <= t || SameInstant(scheduled_[next_scheduled_].time, t))) {
    const Scheduled& s = scheduled_[next_scheduled_++];
    Start(t, s.index, s.value);
    started = true;
  }
  const long head = head_.load(std::memory_order_acquire);
  long tail = tail_.load(std::memory_order_relaxed);
  long last_ticket = 0;
  for (; tail < head; ++tail) {
    const Pending& p = ring_[tail % kRequestCapacity];
    // Checked again: DisableSetting or SetReadOnly may have come after the request.
    if (Check(p.index, p.value).empty()) {
      Start(t, p.index, p.value);
      started = true;
    }
    last_ticket = p.ticket;
  }
  tail_.store(tail, std::memory_order_release);
  if (!had_work && !started) {
    if (last_ticket > 0) applied_ticket_.store(last_ticket, std::memory_order_release);
    return false;
  }
  for (Ramp& r : ramps_) {
    ++r.step;
    const double v = r.step >= r.steps
                         ? r.to
                         : r.from + (r.to - r.from) * (static_cast<double>(r.step) / r.steps);
    Write(r.index, v);
  }
  ramps_.erase(
      std::remove_if(ramps_.begin(), ramps_.end(), [](const Ramp& r) { return r.step >= r.steps; }),
      ramps_.end());
  // After the values: whoever sees the ticket reads the new values.
  if (last_ticket > 0) applied_ticket_.store(last_ticket, std::memory_order_release);
  return true;
}

std::vector<ParameterChange> ParameterTuner::changes() const {
  std::vector<ParameterChange> out;
  out.reserve(records_.size());
  for (const Record& r : records_)
    out.push_back({r.time, infos_[r.index].name, r.old_value, r.new_value});
  return out;
}

}  // namespace forcesync::systems
