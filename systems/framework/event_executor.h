#pragma once

#include <string>
#include <vector>

#include "systems/framework/context.h"

namespace forcesync::systems {

class ParameterTuner;

/// How the events of one instant went.
struct EventStatus {
  bool ok = true;
  double time = 0.0;    ///< the instant [s]
  std::string block;    ///< on a non-finite value: the block where it originates
  std::string port;     ///< its output port, or "discrete state"
  std::string message;  ///< "non-finite value (NaN or Inf) at t = … s in block '…', port '…'"
};

/// Runs the discrete events of a diagram — its periodic updates, then its periodic publishes — at
/// their scheduled instants t = offset + k·period, on a Context. It is the one implementation of a
/// tick: the Simulator calls it between integration steps, a real-time runner against the wall
/// clock, an emulator against its own clock.
///
/// The events of one instant t (RunEvents):
///   0. the due parameter changes of a ParameterTuner, if one is set (SetParameterTuner);
///   1. the context's time is set to t and every output is evaluated at (t, x);
///   2. the due updates run one after another in the root's update order (a block after the blocks
///      whose updates change the inputs its update reads; ties and loops by the order blocks were
///      added); after each, the outputs it affects are re-evaluated, so a later update sees the
///      values of an earlier one of the same instant — as a real controller computes one tick;
///   3. the due publishes run (blocks in the same order), seeing every output of this tick: a block
///      that talks to hardware sends the command computed in this tick;
///   4. the instant is marked done in the context (Context::EventsDoneAt), so a copy of the context
///      continues without repeating it.
/// With `check_finite`, the outputs an update changed are checked after it; a NaN/Inf stops the
/// instant there (later updates and the publishes do not run) with the block and port where it
/// originates. Exceptions of blocks propagate. Allocation-free after construction.
///
/// Which instant comes next is derived from the context's time and phase: after changing the time
/// or restoring a snapshot into the context by hand, call Reset().
class EventExecutor {
 public:
  /// `context` must outlive the executor.
  explicit EventExecutor(Context* context, bool check_finite = true);

  /// Recomputes the schedule: the first instant at or after the context's time, after it if the
  /// context's time is already marked done.
  void Reset();
  /// The next instant with due events (+inf if the diagram has none).
  double NextEventTime() const;
  /// True if events are due at t (t is NextEventTime(), within SameInstant).
  bool HasEventsAt(double t) const;
  /// What may have changed in the context since every output was last evaluated.
  enum class Changed {
    kAnything,  ///< inputs, parameters, state: step 1 evaluates every output
    /// Only time and continuous state (a Simulator between its own instants, which leave every
    /// output current): step 1 evaluates only the outputs that depend on them
    /// (Context::EvalContinuousOutputs); the others would be recomputed to the same values.
    kTimeAndContinuousState,
  };
  /// Runs the events due at t (steps 1–4 above). Throws std::logic_error unless HasEventsAt(t).
  EventStatus RunEvents(double t, Changed changed = Changed::kAnything);
  /// One tick of a diagram without continuous state (a controller against hardware): sets the
  /// time to t and runs the events due at t, if any (then marks t done). Throws std::logic_error if
  /// the diagram has continuous state (use a Simulator), if t is before the context's time, or if
  /// a scheduled instant lies strictly before t and was not run (a skipped tick).
  EventStatus Tick(double t);

  /// Applies `tuner`'s due parameter changes at every event instant, before its updates (step 0
  /// of RunEvents; then step 1 evaluates every output). nullptr: none. The tuner must tune this
  /// executor's context and outlive its use here.
  void SetParameterTuner(ParameterTuner* tuner);
  ParameterTuner* parameter_tuner() const { return tuner_; }

  const Context& context() const { return *context_; }
  long events() const { return events_; }        ///< instants with at least one due event
  long updates() const { return updates_; }      ///< update functions run
  long publishes() const { return publishes_; }  ///< publish functions run

 private:
  EventStatus NonFinite(double t, int update_index);

  Context* context_;
  ParameterTuner* tuner_ = nullptr;
  bool check_finite_;
  std::vector<char> stale_;   ///< per flat output: changed by an update, not re-evaluated yet
  std::vector<long> next_k_;  ///< per event group: the next k
  std::vector<int> due_updates_, due_publishes_;
  long events_ = 0, updates_ = 0, publishes_ = 0;
};

}  // namespace forcesync::systems
