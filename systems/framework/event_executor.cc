#include "systems/framework/event_executor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "systems/framework/flat_system.h"
#include "systems/framework/leaf_system.h"
#include "systems/framework/non_finite_origin.h"
#include "systems/framework/parameter_tuner.h"
#include "systems/framework/schedule.h"

namespace forcesync::systems {

EventExecutor::EventExecutor(Context* context, bool check_finite)
    : context_(context), check_finite_(check_finite) {
  if (context_ == nullptr) throw std::invalid_argument("EventExecutor: null context");
  const FlatSystem& flat = context_->flat();
  due_updates_.reserve(flat.updates().size());
  due_publishes_.reserve(flat.publishes().size());
  stale_.assign(flat.outputs().size(), 0);
  Reset();
}

void EventExecutor::Reset() {
  const double t0 = context_->time();
  const bool done = context_->EventsDoneAt(t0);
  const auto& groups = context_->flat().event_groups();
  next_k_.assign(groups.size(), 0);
  for (size_t g = 0; g < groups.size(); ++g)
    next_k_[g] = FirstScheduledIndex(groups[g].offset, groups[g].period, t0, done);
}

void EventExecutor::SetParameterTuner(ParameterTuner* tuner) { tuner_ = tuner; }

double EventExecutor::NextEventTime() const {
  double t = std::numeric_limits<double>::infinity();
  const auto& groups = context_->flat().event_groups();
  for (size_t g = 0; g < groups.size(); ++g)
    t = std::min(t, groups[g].offset + static_cast<double>(next_k_[g]) * groups[g].period);
  return t;
}

bool EventExecutor::HasEventsAt(double t) const { return SameInstant(NextEventTime(), t); }

EventStatus EventExecutor::NonFinite(double t, int update_index) {
  Context& c = *context_;
  const FlatSystem& flat = c.flat();
  const auto& ports = flat.outputs();
  const int bad = FindNonFiniteOrigin(c);
  const LeafSystem* system =
      update_index >= 0
          ? flat.leaves()[flat.updates()[update_index].leaf].system
          : (bad >= 0 ? static_cast<const LeafSystem*>(&ports[bad]->system()) : nullptr);
  const FlatSystem::Leaf& leaf = flat.leaves()[system ? flat.LeafIndexOf(*system) : 0];
  bool state_finite = true;
  for (int i = leaf.xd_begin; i < leaf.xd_begin + leaf.xd_size; ++i)
    state_finite = state_finite && std::isfinite(c.discrete_state()[i]);
  const bool own_state = bad < 0 || &ports[bad]->system() == leaf.system;
  EventStatus s;
  s.ok = false;
  s.time = t;
  // No output is non-finite (then it is the state), or the block's own state is.
  if (bad < 0 || (own_state && !state_finite)) {
    s.block = leaf.system->path();
    s.port = "discrete state";
  } else {
    s.block = ports[bad]->system().path();
    s.port = ports[bad]->name();
  }
  s.message = "non-finite value (NaN or Inf) at t = " + FormatTime(t) + " s in block '" + s.block +
              "', " + (s.port == "discrete state" ? s.port : "port '" + s.port + "'");
  return s;
}

EventStatus EventExecutor::RunEvents(double t, Changed changed) {
  if (!HasEventsAt(t))
    throw std::logic_error("EventExecutor::RunEvents: no events are due at t = " + FormatTime(t) +
                           " s; the next are at " + FormatTime(NextEventTime()) + " s");
  Context& c = *context_;
  const FlatSystem& flat = c.flat();
  const auto& groups = flat.event_groups();
  due_updates_.clear();
  due_publishes_.clear();
  for (size_t g = 0; g < groups.size(); ++g) {
    const double tg = groups[g].offset + static_cast<double>(next_k_[g]) * groups[g].period;
    if (!SameInstant(tg, t)) continue;
    due_updates_.insert(due_updates_.end(), groups[g].updates.begin(), groups[g].updates.end());
    due_publishes_.insert(due_publishes_.end(), groups[g].publishes.begin(),
                          groups[g].publishes.end());
    ++next_k_[g];
  }
  std::sort(due_updates_.begin(), due_updates_.end());
  std::sort(due_publishes_.begin(), due_publishes_.end());
  EventStatus status;
  status.time = t;
  c.SetTime(t);
  // A changed parameter may change any output: evaluate them all.
  if (tuner_ != nullptr && tuner_->ApplyDue(t)) changed = Changed::kAnything;
  if (changed == Changed::kTimeAndContinuousState) {
    c.EvalContinuousOutputs();
  } else {
    c.EvalOutputs();
  }
  const auto& ports = flat.outputs();
  for (int u : due_updates_) {
    const FlatSystem::Update& update = flat.updates()[u];
    const FlatSystem::Leaf& leaf = flat.leaves()[update.leaf];
    std::span<double> state(c.mutable_discrete_state().data() + leaf.xd_begin, leaf.xd_size);
    leaf.system->periodic_updates()[update.event].update(c, state);
    ++updates_;
    for (int o : update.affected) stale_[o] = 1;
    for (int o : update.recompute) {
      ports[o]->calc()(c, c.output_value(o));
      stale_[o] = 0;
    }
    if (!check_finite_) continue;
    // The outputs show what the update produced; scanning the whole state (a learning memory holds
    // thousands of values) would cost more than the update itself.
    for (int o : update.recompute)
      if (!c.output_value(o).AllFinite()) {
        ++events_;
        std::fill(stale_.begin(), stale_.end(), 0);
        return NonFinite(t, u);
      }
  }
  // What no later update read: once, in evaluation order.
  bool finite = true;
  for (int o : flat.eval_order()) {
    if (!stale_[o]) continue;
    stale_[o] = 0;
    ports[o]->calc()(c, c.output_value(o));
    if (check_finite_) finite = finite && c.output_value(o).AllFinite();
  }
  if (!finite) {
    ++events_;
    return NonFinite(t, -1);
  }
  for (int p : due_publishes_) {
    const FlatSystem::Publish& publish = flat.publishes()[p];
    flat.leaves()[publish.leaf].system->periodic_publishes()[publish.event].publish(c);
    ++publishes_;
  }
  ++events_;
  c.MarkEventsDone(t);
  return status;
}

EventStatus EventExecutor::Tick(double t) {
  Context& c = *context_;
  if (c.flat().num_continuous_states() > 0)
    throw std::logic_error("EventExecutor::Tick: '" + c.flat().root().name() + "' has " +
                           std::to_string(c.flat().num_continuous_states()) +
                           " continuous states; integrate it with a Simulator");
  if (t < c.time() && !SameInstant(t, c.time()))
    throw std::logic_error("EventExecutor::Tick: t = " + FormatTime(t) +
                           " s is before the context's time " + FormatTime(c.time()) + " s");
  const double next = NextEventTime();
  if (next < t && !SameInstant(next, t))
    throw std::logic_error("EventExecutor::Tick: the events at t = " + FormatTime(next) +
                           " s were not run before t = " + FormatTime(t) +
                           " s (tick every scheduled instant, in order)");
  if (SameInstant(next, t)) return RunEvents(t);
  c.SetTime(t);
  c.MarkEventsDone(t);
  EventStatus status;
  status.time = t;
  return status;
}

}  // namespace forcesync::systems
