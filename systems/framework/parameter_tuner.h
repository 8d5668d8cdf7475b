#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "systems/framework/context.h"

namespace forcesync::systems {

class LeafSystem;

/// One applied change of a parameter during a run: at the tick `time` [s] parameter `name`
/// ("path/block.parameter", as Context::ParameterInfos() names it) went from `old_value` to
/// `new_value` (the target: a ramped parameter reaches it over its ramp time).
struct ParameterChange {
  double time;
  std::string name;
  double old_value;
  double new_value;
};

/// What ParameterTuner::Request answers at once (before the change applies).
struct ParameterRequestResult {
  bool accepted = false;
  std::string reason;  ///< why it was refused (empty if accepted)
  long ticket = 0;     ///< accepted: applied once applied_ticket() ≥ ticket
};

/// Changes the numeric parameters of a running diagram at tick boundaries, bumplessly, and records
/// every change. It is what `simulate --set-at T:NAME=VALUE` schedules in advance and what a live
/// client (live::FoxgloveServer's setParameters) requests while the run goes on; both go through
/// one path (ApplyDue), so a run with the live changes scheduled in advance at the recorded times
/// reproduces the live run bit for bit.
///
/// Who calls what:
/// - the caller, before the run: Schedule(), SetReadOnly(), DisableSetting();
/// - any thread, during the run: Request() (thread-safe; never blocks the tick: a fixed ring of
///   kRequestCapacity pending requests, single consumer), Value(), applied_ticket(),
///   parameters(), CheckRequest();
/// - the tick, at every event instant before its discrete updates: ApplyDue(t) (EventExecutor
///   does it when given the tuner: EventExecutor::SetParameterTuner, Simulator::SetParameterTuner).
///   Allocation-free unless more than kChangeReserve changes are recorded in one run.
///
/// A change applies at the first tick at or after it is due (scheduled: its time; live: the tick
/// after the request arrived), before that tick's updates, so the tick's outputs and updates
/// already see it. Bumpless, by the parameter's declaration (LeafSystem::NumericParameter):
/// - ramp_time = 0: written at once, then the block's LeafSystem::OnParameterChanged hook runs
///   (the block keeps its outputs continuous: its state absorbs the change, or the hook
///   re-initialises the state and recomputes what the block cached from the parameter);
/// - ramp_time T > 0: moved linearly from the value it has to the new one over
///   N = max(1, round(T / tick_period)) ticks (1/N of the way at the first tick, the new value at
///   the N-th), the hook after each step. A new change of a ramping parameter starts a new ramp
///   from where it is.
/// Refused (with the reason, nothing changed): an unknown name, a value that is not finite or is
/// outside the declared range, a parameter marked read-only, any change while setting is
/// disabled.
///
/// Not in the Context: a snapshot (Context::Clone) does not carry pending changes or ramps.
class ParameterTuner {
 public:
  static constexpr int kRequestCapacity = 64;
  static constexpr int kChangeReserve = 1024;

  /// Tunes the parameters of `context` (which must outlive the tuner). `tick_period` > 0 [s] is
  /// the period of the loop that calls ApplyDue (the controller's), used to turn ramp times into
  /// ticks.
  ParameterTuner(Context* context, double tick_period);
  ~ParameterTuner();
  ParameterTuner(const ParameterTuner&) = delete;
  ParameterTuner& operator=(const ParameterTuner&) = delete;

  /// Every numeric parameter of the context: name, default, range, unit, ramp time (fixed for the
  /// tuner's life; the index is the Context's parameter-vector index).
  const std::vector<ParameterInfo>& parameters() const { return infos_; }
  /// Index of a parameter by its full name, −1 if there is none.
  int IndexOf(std::string_view name) const;

  /// Marks parameter `name` read-only (ParameterError if there is none); `reason` is told to
  /// whoever tries to set it.
  void SetReadOnly(std::string_view name, std::string reason);
  /// Marks every parameter whose name starts with `prefix` read-only (e.g. "world/": the plant's
  /// parameters on a rig). Returns how many were marked.
  int SetReadOnlyPrefix(std::string_view prefix, std::string reason);
  /// Refuses every change from now on (`hardware` without --live-tune), with `reason`.
  void DisableSetting(std::string reason);
  bool setting_enabled() const { return enabled_.load(std::memory_order_acquire); }
  /// True if parameter `index` can be set now (setting enabled, not read-only).
  bool IsSettable(int index) const;
  /// Empty if `value` may be requested for `name` now, else the reason naming the parameter, the
  /// value and what is allowed.
  std::string CheckRequest(std::string_view name, double value) const;

  /// Schedules a change at time `time` [s] (applied at the first tick at or after it): what
  /// `simulate --set-at T:NAME=VALUE` does. Throws ParameterError with CheckRequest's reason.
  /// Call before the run (not thread-safe with ApplyDue).
  void Schedule(double time, std::string_view name, double value);
  /// Schedule() from the text of `--set-at T:NAME=VALUE` ("1.25:controller/inner.K1=8"). Throws
  /// ParameterError naming the text and the form expected, or Schedule()'s reason.
  void ScheduleText(std::string_view text);
  /// Requests a change at the next tick. Thread-safe, never waits for the tick; refused at once
  /// with the reason (CheckRequest's, or a full request ring).
  ParameterRequestResult Request(std::string_view name, double value);

  /// Applies what is due at the tick t [s]: scheduled changes with time ≤ t, then live requests in
  /// the order they came, then one step of every ramp. Returns true if any parameter changed (the
  /// tick must then evaluate every output). Called by the tick's thread only.
  bool ApplyDue(double t);

  /// The last value the tick wrote of parameter `index` (any thread; the context's value at the
  /// last ApplyDue that changed something, or at construction).
  double Value(int index) const { return values_[index].load(std::memory_order_relaxed); }
  /// The ticket of the last live request applied (any thread).
  long applied_ticket() const { return applied_ticket_.load(std::memory_order_acquire); }
  /// True while some parameter is ramping.
  bool ramping() const { return !ramps_.empty(); }

  /// The changes applied so far, in order (call from the tick's thread, or after the run).
  std::vector<ParameterChange> changes() const;
  /// Forgets the recorded changes (e.g. after writing them out).
  void ClearChanges() { records_.clear(); }

 private:
  struct Target {
    const LeafSystem* block;
    int local_index;
  };
  struct Pending {
    int index;
    double value;
    long ticket;
  };
  struct Scheduled {
    double time;
    int index;
    double value;
  };
  struct Ramp {
    int index;
    double from, to;
    int step, steps;
  };
  struct Record {
    double time;
    int index;
    double old_value, new_value;
  };
  std::string Check(int index, double value) const;
  void Start(double t, int index, double value);
  void Write(int index, double value);

  Context* context_;
  double tick_period_;
  std::vector<ParameterInfo> infos_;
  std::vector<Target> targets_;
  std::vector<std::string> read_only_;  ///< per parameter: the reason, empty if settable
  std::atomic<bool> enabled_{true};
  std::string disabled_reason_;
  std::unique_ptr<std::atomic<double>[]> values_;
  // Live requests: a single-consumer ring; producers serialise on a mutex the tick never takes.
  std::mutex producer_mutex_;
  Pending ring_[kRequestCapacity];
  std::atomic<long> head_{0};  ///< next slot to write (producers)
  std::atomic<long> tail_{0};  ///< next slot to read (the tick)
  long next_ticket_ = 1;
  std::atomic<long> applied_ticket_{0};
  std::vector<Scheduled> scheduled_;
  size_t next_scheduled_ = 0;
  std::vector<Ramp> ramps_;
  std::vector<Record> records_;
};

}  // namespace forcesync::systems
