#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "systems/framework/abstract_value.h"
#include "systems/framework/input_port.h"
#include "systems/framework/output_port.h"

namespace forcesync::systems {

class System;
class FlatSystem;

/// A numeric parameter of a diagram, as an entry of Context's parameter vector.
struct ParameterInfo {
  std::string name;  ///< "path/block.parameter"
  double default_value;
  double lower;
  double upper;
  std::string unit;        ///< as declared ("" for none)
  double ramp_time = 0.0;  ///< LeafSystem::NumericParameter::ramp_time [s]
};

/// Everything that changes during a run of one root system:
/// - time, and the phase of the current instant: whether its discrete events (and a simulator's
///   log rows) have run, so that a copy continues exactly where the original was;
/// - the dynamic state: one flat continuous-state vector and one flat discrete-state vector (each
///   block owns a contiguous slice of each), readable and settable as one named vector;
/// - the numeric parameters, also as one named vector with ranges;
/// - the cache: what blocks compute at a tick but is not state (held output copies,
///   discretisations keyed on parameters, values of the continuous state shared by a block's
///   outputs and derivatives, keyed on continuous_state_serial()), and the value of every output
///   port (overwritten by evaluation in the root's static order; there is no invalidation).
/// Made once by System::CreateDefaultContext(); stepping allocates nothing. Clone() makes an
/// independent copy; SetFrom() restores one (without allocating).
class Context {
 public:
  /// Per-block view into the flat arrays; used by LeafSystem's accessors.
  struct LeafData {
    int xc_begin = 0, xc_size = 0;
    int xd_begin = 0, xd_size = 0;
    int cache_begin = 0, cache_size = 0;
    int p_begin = 0, p_size = 0;
    int input_begin = 0, input_size = 0;  ///< its inputs in input_source()'s numbering
  };

  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  /// A deep copy: time, phase, state, parameters, cache, output values and fixed inputs. The copy
  /// belongs to the same system (which must outlive it) and is independent of this context.
  std::unique_ptr<Context> Clone() const;
  /// Makes this context equal to `other`, a context of the same system (DiagramError otherwise).
  /// Allocation-free, so that analysis can restore a snapshot in a loop.
  void SetFrom(const Context& other);

  double time() const { return time_; }
  /// Sets the time. The phase is kept: events at the new time run unless they are marked done.
  void SetTime(double t) { time_ = t; }

  /// True if the events (and log rows) of instant `t` have run: set by the EventExecutor and the
  /// Simulator when they finish an instant.
  bool EventsDoneAt(double t) const { return t == events_done_time_; }
  /// The instant whose events ran last (−inf before the first).
  double events_done_time() const { return events_done_time_; }
  void MarkEventsDone(double t) { events_done_time_ = t; }
  /// Forgets that any instant ran (the events of the current time will run).
  void ClearEventsDone() { events_done_time_ = -std::numeric_limits<double>::infinity(); }

  const Eigen::VectorXd& continuous_state() const { return xc_; }
  /// The continuous state, writable. Every call counts as a change of it (see
  /// continuous_state_serial()): write through the reference at once, do not keep it.
  Eigen::VectorXd& mutable_continuous_state() {
    xc_serial_ += 1.0;
    return xc_;
  }
  /// A number that changes whenever the continuous state may have changed
  /// (mutable_continuous_state(), SetContinuousState, SetDynamicState; Clone and SetFrom copy it
  /// with the cache). A block's cached values of the continuous state (e.g. sin/cos of joint angles
  /// shared by its outputs and derivatives) are current if they were computed at the same serial:
  /// one comparison instead of comparing the state. A whole number counted in a double (exact for
  /// 2^53 changes: centuries of right-hand sides at 1 MHz) so that a block keeps it in its cache
  /// of doubles and compares it without a conversion in every evaluation.
  double continuous_state_serial() const { return xc_serial_; }
  const Eigen::VectorXd& discrete_state() const { return xd_; }
  Eigen::VectorXd& mutable_discrete_state() { return xd_; }
  const Eigen::VectorXd& parameters() const { return p_; }
  const Eigen::VectorXd& cache() const { return cache_; }
  /// The cache is not state: blocks write it from update functions through a const Context.
  double* mutable_cache_data() const { return cache_.data(); }

  /// The slice of `block` (a leaf of this context's root). Setters check the size and name the
  /// block.
  Eigen::VectorXd GetContinuousState(const System& block) const;
  void SetContinuousState(const System& block, const Eigen::VectorXd& value);
  Eigen::VectorXd GetDiscreteState(const System& block) const;
  void SetDiscreteState(const System& block, const Eigen::VectorXd& value);
  /// Numeric parameters by block and name; SetParameter refuses values out of the declared range.
  double GetParameter(const System& block, std::string_view name) const;
  void SetParameter(const System& block, std::string_view name, double value);

  /// The dynamic state of the whole diagram as one vector: [continuous state; discrete state].
  int num_dynamic_states() const { return static_cast<int>(xc_.size() + xd_.size()); }
  Eigen::VectorXd GetDynamicState() const;
  /// Writes the dynamic state into `out` (num_dynamic_states() doubles); allocation-free.
  void GetDynamicState(std::span<double> out) const;
  /// Sets the dynamic state (size num_dynamic_states(), DiagramError otherwise); allocation-free.
  void SetDynamicState(std::span<const double> value);
  void SetDynamicState(const Eigen::VectorXd& value) {
    SetDynamicState(std::span<const double>(value.data(), static_cast<size_t>(value.size())));
  }
  /// "path/block.component" of every entry of the dynamic-state vector.
  std::vector<std::string> DynamicStateNames() const;

  /// All numeric parameters as one vector, their names and ranges.
  std::vector<ParameterInfo> ParameterInfos() const;
  /// Sets every parameter; refuses (ParameterError naming the parameter, the value and its range,
  /// nothing changed) a wrong size or any value out of range.
  void SetParameterVector(const Eigen::VectorXd& value);
  /// Sets entry `index` of the parameter vector; refuses (ParameterError naming the parameter, the
  /// value and its range) an index or value out of range. Allocation-free when it succeeds.
  void SetParameterAt(int index, double value);

  /// Gives an input port of the root system a value (a root's inputs have no source otherwise).
  template <typename T>
  void FixInputPort(const InputPort<T>& port, const std::type_identity_t<T>& value) {
    AbstractValue& slot = FixedInputSlot(port.base());
    CheckFixedSize(port.base(), PortTraits<T>::Size(value));
    static_cast<Value<T>&>(slot).value = value;
  }
  /// The value of an output port as last evaluated (see System::CalcOutputs via EvalOutputs()).
  template <typename T>
  const T& GetOutput(const OutputPort<T>& port) const {
    return static_cast<const Value<T>&>(OutputValue(port.base())).value;
  }
  const AbstractValue& OutputValue(const OutputPortBase& port) const;

  /// Evaluates every output port of the tree at the current time and state, in the static order.
  void EvalOutputs() const;
  /// Evaluates only the outputs that can change between events (FlatSystem::continuous_eval_order);
  /// the simulator's right-hand side uses it. The others must be current (they are after any
  /// EvalOutputs() or discrete event).
  void EvalContinuousOutputs() const;
  /// Evaluates only what derivative functions read (FlatSystem::derivative_eval_order).
  void EvalDerivativeInputs() const;

  const FlatSystem& flat() const { return *flat_; }
  const LeafData& leaf_data(int leaf_index) const { return leaves_[leaf_index]; }
  /// Output value by flat index (FlatSystem numbering).
  AbstractValue& output_value(int flat_index) const { return *outputs_[flat_index]; }
  /// The value an input reads, by flat input index (the inputs of all leaves, leaf by leaf, each
  /// leaf's in port order: LeafData::input_begin + port index). Resolved once, when the context is
  /// made, so that a block's EvalInput is one indexed load.
  const AbstractValue* input_source(int flat_input) const { return inputs_[flat_input]; }

 private:
  friend class System;
  explicit Context(std::shared_ptr<const FlatSystem> flat);
  AbstractValue& FixedInputSlot(const InputPortBase& port);
  static void CheckFixedSize(const InputPortBase& port, int size);
  const LeafData& DataOf(const System& block) const;

  std::shared_ptr<const FlatSystem> flat_;
  double time_ = 0.0;
  double events_done_time_ = -std::numeric_limits<double>::infinity();
  double xc_serial_ = 0.0;
  Eigen::VectorXd xc_;
  Eigen::VectorXd xd_;
  Eigen::VectorXd p_;
  mutable Eigen::VectorXd cache_;
  std::vector<std::unique_ptr<AbstractValue>> outputs_;
  std::vector<std::unique_ptr<AbstractValue>> fixed_inputs_;
  std::vector<const AbstractValue*> inputs_;  ///< what each leaf input reads (input_source())
  std::vector<LeafData> leaves_;
  struct EvalItem {
    const OutputPortBase::CalcFunction* calc;
    AbstractValue* value;
  };
  std::vector<EvalItem> eval_;  ///< the evaluation order, resolved to functions and slots
  std::vector<EvalItem> continuous_eval_;
  std::vector<EvalItem> derivative_eval_;
};

}  // namespace forcesync::systems
