#pragma once

#include <Eigen/Core>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "systems/framework/context.h"
#include "systems/framework/state_names.h"
#include "systems/framework/system.h"

namespace forcesync::systems {

/// The ramp time [s] of the blocks' ramped parameters (LeafSystem::DeclareParameterRamp): long
/// enough that a gain change moves the command by 1/100 of its step per tick of a 1 kHz loop,
/// short enough that a tuned gain is in force within a tenth of a second.
inline constexpr double kBumplessRampTime = 0.1;

/// A block: the unit that computes. A subclass declares, in its constructor,
/// - input ports:  `u_ = DeclareInputPort<Eigen::Vector2d>("u");`
/// - output ports: `y_ = DeclareOutputPort<Eigen::Vector2d>("y", &MyBlock::CalcY,
///                  Feedthrough::On({u_.index()}));` (a const member function, or any callable
///                  `(const Context&, T*)`),
/// - continuous state (one slice of the diagram's flat state vector) and overrides
///   DoCalcTimeDerivatives,
/// - discrete state (one vector, the block's dynamic state only) and any number of periodic
///   updates (period, offset) that change it in place,
/// - a cache (one vector of doubles) for what an update computes but is not state: the held
///   copies of the outputs of a tick, a discretisation keyed on the parameters it was made from,
/// - periodic publishes, which run after every update of their instant and may talk to the
///   outside world but change nothing in the Context,
/// - numeric parameters with an allowed range, held in the Context so sweeps can vary them.
/// Reading inputs, state, cache and parameters goes through the accessors below; none allocates.
///
/// State and cache: the state is what determines the future of the block from an instant whose
/// events have not run yet (what analysis may read, perturb and restore: Context's dynamic-state
/// vector). Everything else a block remembers goes in the cache, which the framework owns, copies
/// with Context::Clone() and never treats as state. An update typically writes its outputs for the
/// tick into the cache (they must show the pre-update state, docs/controller_recipe.md §3) and
/// then advances the state.
class LeafSystem : public System {
 public:
  using UpdateFunction = std::function<void(const Context&, std::span<double>)>;
  using PublishFunction = std::function<void(const Context&)>;

  /// One periodic discrete update: runs at t = offset + k·period, k = 0, 1, 2, …
  struct PeriodicUpdate {
    double period;
    double offset;
    UpdateFunction update;  ///< writes the new state in place (and the cache through the block)
    /// The inputs the update reads (Feedthrough::All() unless declared narrower). The update order
    /// puts a block after the blocks whose updates change the inputs it reads here.
    Feedthrough reads = Feedthrough::All();
  };
  /// One periodic publish: runs at t = offset + k·period after every update of that instant.
  struct PeriodicPublish {
    double period;
    double offset;
    PublishFunction publish;
  };
  struct NumericParameter {
    std::string name;
    double default_value;
    double lower;
    double upper;
    std::string unit;  ///< "N s/m", "rad/s", "" for none (dimensionless or unknown)
    /// How a change during a run reaches the block without a jump of its outputs (bumpless):
    /// 0 = at once (the block's state absorbs it, or the block's OnParameterChanged re-initialises
    /// its state); > 0 = ramped linearly from the old to the new value over this time [s]
    /// (ParameterTuner), for a parameter that an output reads algebraically (a gain on an error).
    double ramp_time = 0.0;
  };

  bool is_diagram() const final { return false; }

  int continuous_state_size() const { return static_cast<int>(initial_continuous_.size()); }
  int discrete_state_size() const { return static_cast<int>(initial_discrete_.size()); }
  int cache_size() const { return static_cast<int>(initial_cache_.size()); }
  const Eigen::VectorXd& initial_continuous_state() const { return initial_continuous_; }
  const Eigen::VectorXd& initial_discrete_state() const { return initial_discrete_; }
  const Eigen::VectorXd& initial_cache() const { return initial_cache_; }
  /// Names of the state components, one per component ("q1", "memory[3]"); "xc[i]" / "xd[i]"
  /// where the block declared none.
  std::string ContinuousStateName(int i) const;
  std::string DiscreteStateName(int i) const;
  /// The names as declared, one per component (empty if the block declared none).
  std::vector<std::string> continuous_state_names() const { return continuous_names_.Expand(); }
  std::vector<std::string> discrete_state_names() const { return discrete_names_.Expand(); }
  const std::vector<PeriodicUpdate>& periodic_updates() const { return updates_; }
  const std::vector<PeriodicPublish>& periodic_publishes() const { return publishes_; }
  const std::vector<NumericParameter>& numeric_parameters() const { return parameters_; }
  /// Index of a parameter by name; throws ParameterError naming the block and its parameters.
  int GetParameterIndex(std::string_view name) const;

  /// Called by ParameterTuner right after it wrote a new value of parameter `index` (of this
  /// block) into `context` during a run, at a tick boundary before the tick's updates:
  /// `old_value` is what it replaced. A block whose outputs would jump, or whose cached values
  /// derived from the parameter would go stale, re-initialises its state or recomputes its cache
  /// here (the impedance filter its Φ, Γ), so that the change is bumpless. Default: nothing (the
  /// state absorbs the change, or the parameter is ramped: NumericParameter::ramp_time).
  /// Allocation-free.
  virtual void OnParameterChanged(Context& context, int index, double old_value) const;

  /// Writes the time derivatives of this block's continuous state. Called by the simulator with the
  /// outputs that blocks with continuous state read evaluated at the current (t, x) (the block's
  /// own inputs are current; other outputs of the diagram may not be).
  virtual void DoCalcTimeDerivatives(const Context& context, std::span<double> derivatives) const;

  /// The block's index in its root's flat layout (assigned when its root diagram is built).
  int leaf_index() const { return layout_.leaf_index; }

 protected:
  explicit LeafSystem(std::string name) : System(std::move(name)) {}

  template <typename T>
  InputPort<T> DeclareInputPort(std::string name, const T& model = DefaultPortValue<T>()) {
    return InputPort<T>(&AddInputPort(std::move(name), std::make_unique<Value<T>>(model)));
  }
  /// `calc(context, T* out)` writes the value. `model` fixes the size of dynamic types.
  template <typename T, typename Calc>
  OutputPort<T> DeclareOutputPort(std::string name, Calc calc, Feedthrough feedthrough,
                                  const T& model = DefaultPortValue<T>()) {
    auto erased = [calc = std::move(calc)](const Context& c, AbstractValue& v) {
      calc(c, &static_cast<Value<T>&>(v).value);
    };
    return OutputPort<T>(&AddOutputPort(std::move(name), std::make_unique<Value<T>>(model),
                                        std::move(erased), std::move(feedthrough)));
  }
  /// The same with a const member function of the block: `&MyBlock::CalcY`.
  template <typename T, class Derived>
  OutputPort<T> DeclareOutputPort(std::string name, void (Derived::*calc)(const Context&, T*) const,
                                  Feedthrough feedthrough, const T& model = DefaultPortValue<T>()) {
    const Derived* self = static_cast<const Derived*>(this);
    return DeclareOutputPort<T>(
        std::move(name), [self, calc](const Context& c, T* y) { (self->*calc)(c, y); },
        std::move(feedthrough), model);
  }
  /// Declares the block's continuous state with its initial value (and optional component names,
  /// one per component).
  void DeclareContinuousState(const Eigen::VectorXd& initial, StateNames names = {});
  /// Declares the block's discrete (dynamic) state with its initial value (and optional component
  /// names, one per component: {"x_h_hat", …}, or IndexedNames("memory", N) for "memory[0]" …).
  void DeclareDiscreteState(const Eigen::VectorXd& initial, StateNames names = {});
  /// Declares the block's cache with its initial value (see the class comment).
  void DeclareCache(const Eigen::VectorXd& initial);
  /// Adds a periodic update of the discrete state; period > 0, offset ≥ 0. `reads` names the
  /// inputs the update reads (only those order it after other blocks' updates).
  void DeclarePeriodicDiscreteUpdate(double period, double offset, UpdateFunction update,
                                     Feedthrough reads = Feedthrough::All());
  /// The same with a const member function of the block: `&MyBlock::Update`.
  template <class Derived>
  void DeclarePeriodicDiscreteUpdate(double period, double offset,
                                     void (Derived::*update)(const Context&, std::span<double>)
                                         const,
                                     Feedthrough reads = Feedthrough::All()) {
    const Derived* self = static_cast<const Derived*>(this);
    DeclarePeriodicDiscreteUpdate(
        period, offset, UpdateFunction([self, update](const Context& c, std::span<double> x) {
          (self->*update)(c, x);
        }),
        std::move(reads));
  }
  /// Adds a periodic publish; period > 0, offset ≥ 0. It runs after all updates of its instant,
  /// seeing their results, and must not change the Context.
  void DeclarePeriodicPublish(double period, double offset, PublishFunction publish);
  template <class Derived>
  void DeclarePeriodicPublish(double period, double offset,
                              void (Derived::*publish)(const Context&) const) {
    const Derived* self = static_cast<const Derived*>(this);
    DeclarePeriodicPublish(period, offset, PublishFunction([self, publish](const Context& c) {
                             (self->*publish)(c);
                           }));
  }
  /// Declares a scalar parameter; the default must lie in [lower, upper]; `unit` is shown with
  /// it (live parameters, docs), "" for none. Returns its index.
  int DeclareNumericParameter(std::string name, double default_value, double lower, double upper,
                              std::string unit = "");
  /// Declares how a change of parameter `index` during a run stays bumpless: ramped linearly
  /// over `seconds` > 0 (see NumericParameter::ramp_time). Without it a change applies at once.
  void DeclareParameterRamp(int index, double seconds);

  // --- accessors for calc, derivative and update functions (no allocation, no look-up: the
  // block's offsets into its root's flat arrays are held by the block, see layout_) ---
  template <typename T>
  const T& EvalInput(const Context& context, const InputPort<T>& port) const {
    return static_cast<const Value<T>*>(context.input_source(layout_.input_begin + port.index()))
        ->value;
  }
  std::span<const double> continuous_state(const Context& context) const {
    return {context.continuous_state().data() + layout_.xc_begin,
            static_cast<size_t>(initial_continuous_.size())};
  }
  template <int N>
  Eigen::Map<const Eigen::Matrix<double, N, 1>> continuous_state(const Context& context) const {
    return Eigen::Map<const Eigen::Matrix<double, N, 1>>(context.continuous_state().data() +
                                                         layout_.xc_begin);
  }
  std::span<const double> discrete_state(const Context& context) const {
    return {context.discrete_state().data() + layout_.xd_begin,
            static_cast<size_t>(initial_discrete_.size())};
  }
  std::span<const double> cache(const Context& context) const {
    return {context.cache().data() + layout_.cache_begin,
            static_cast<size_t>(initial_cache_.size())};
  }
  /// The block's cache, writable: for update functions (and caches filled on demand), never for
  /// the dynamic state.
  std::span<double> mutable_cache(const Context& context) const {
    return {context.mutable_cache_data() + layout_.cache_begin,
            static_cast<size_t>(initial_cache_.size())};
  }
  double parameter(const Context& context, int index) const {
    return context.parameters()[layout_.p_begin + index];
  }
  /// The block's discrete state, writable: for OnParameterChanged (updates get theirs as an
  /// argument).
  std::span<double> mutable_discrete_state(Context& context) const {
    return {context.mutable_discrete_state().data() + layout_.xd_begin,
            static_cast<size_t>(initial_discrete_.size())};
  }

 private:
  friend class FlatSystem;
  Eigen::VectorXd initial_continuous_;
  StateNames continuous_names_;
  Eigen::VectorXd initial_discrete_;
  StateNames discrete_names_;
  Eigen::VectorXd initial_cache_;
  std::vector<PeriodicUpdate> updates_;
  std::vector<PeriodicPublish> publishes_;
  std::vector<NumericParameter> parameters_;
  // Where the block sits in its root's flat layout: its leaf index and the first entry of each of
  // its slices (Context::LeafData has the same numbers; held here too so that an accessor reads
  // one member instead of following the context's per-leaf table in every evaluation). Written
  // by FlatSystem while its root diagram is built (DiagramBuilder::Build; again for an enclosing
  // diagram), never while a context is made or used, so that diagrams built and run in parallel
  // threads share nothing. All zero for a lone block, which is its own root; a block inside a
  // diagram cannot make a context of its own (System::CreateDefaultContext).
  struct Layout {
    int leaf_index = 0;
    int xc_begin = 0, xd_begin = 0, cache_begin = 0, p_begin = 0, input_begin = 0;
  };
  Layout layout_;
};

/// "name[0]", …, "name[n−1]", for DeclareDiscreteState / DeclareContinuousState.
inline StateNames IndexedNames(const std::string& name, int n) {
  return StateNames::Indexed(name, n);
}
/// The concatenation of name lists (e.g. JoinNames({{"c_h_hat"}, IndexedNames("memory", N)})).
inline StateNames JoinNames(std::initializer_list<StateNames> parts) {
  StateNames out;
  for (const StateNames& p : parts) out.Append(p);
  return out;
}

}  // namespace forcesync::systems
