#pragma once

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace forcesync::systems {

class System;
class LeafSystem;
class OutputPortBase;
class InputPortBase;

/// The tree of a root system flattened to its leaves, computed once: where each leaf's state and
/// parameters sit in the flat vectors, which output each input reads, the static evaluation order
/// of all outputs, and the schedule of periodic updates. Building it is where algebraic loops and
/// unconnected inputs are found. Internal to the framework and simulator.
class FlatSystem {
 public:
  /// A source of an input: a leaf output (flat index ≥ 0) or a root input port (−1 − index).
  using Source = int;

  struct Leaf {
    const LeafSystem* system;
    int xc_begin, xc_size, xd_begin, xd_size, cache_begin, cache_size, p_begin, p_size;
    int output_begin;  ///< flat index of its output 0
    int input_begin;   ///< flat index of its input 0 (the leaves' inputs, leaf by leaf)
    std::vector<Source> input_sources;
  };

  /// One periodic update of one leaf, with what must be re-evaluated after it.
  struct Update {
    int leaf;
    int event;  ///< index into the leaf's periodic_updates()
    double period, offset;
    /// The outputs the update changes (its leaf's and everything computed from them through
    /// feedthrough), flat indices in evaluation order.
    std::vector<int> affected;
    /// The part of `affected` to re-evaluate right after the update: the leaf's own outputs and
    /// what later updates (in update order) read, directly or through feedthrough. The rest is
    /// re-evaluated once, at the end of the instant.
    std::vector<int> recompute;
  };

  /// One periodic publish of one leaf.
  struct Publish {
    int leaf;
    int event;  ///< index into the leaf's periodic_publishes()
    double period, offset;
  };

  /// The events sharing (period, offset): `updates` are indices into updates(), in update order;
  /// `publishes` indices into publishes(), in the same block order (blocks without updates last,
  /// in insertion order).
  struct EventGroup {
    double period, offset;
    std::vector<int> updates;
    std::vector<int> publishes;
  };

  /// Flattens `root`. Throws DiagramError for unconnected inputs (not at the root) and algebraic
  /// loops (the message lists the loop as block.port names). If assign_indices, stores each leaf's
  /// index in the leaf: DiagramBuilder::Build() does so for the diagram it builds (and again for an
  /// enclosing diagram), never CreateDefaultContext(), so that contexts are made without writing to
  /// the system.
  FlatSystem(const System& root, bool assign_indices);

  const System& root() const { return *root_; }
  const std::vector<Leaf>& leaves() const { return leaves_; }
  const std::vector<const OutputPortBase*>& outputs() const { return outputs_; }
  const std::vector<int>& eval_order() const { return eval_order_; }
  /// The outputs (in evaluation order) that can change between events: those that read time or
  /// continuous state, and everything computed from them. The rest change only at events.
  const std::vector<int>& continuous_eval_order() const { return continuous_eval_order_; }
  /// The part of continuous_eval_order() that the blocks with continuous state read (directly or
  /// through feedthrough): what a right-hand-side evaluation must compute.
  const std::vector<int>& derivative_eval_order() const { return derivative_eval_order_; }
  const std::vector<int>& continuous_leaves() const { return continuous_leaves_; }
  const std::vector<Update>& updates() const { return updates_; }
  const std::vector<Publish>& publishes() const { return publishes_; }
  const std::vector<EventGroup>& event_groups() const { return groups_; }
  /// Flat output index behind each output port of the root.
  const std::vector<int>& root_output_sources() const { return root_output_sources_; }
  int num_continuous_states() const { return num_xc_; }
  int num_discrete_states() const { return num_xd_; }
  int num_parameters() const { return num_p_; }
  int num_cache_entries() const { return num_cache_; }
  /// Leaf index of a system in this tree, or −1.
  int LeafIndexOf(const System& system) const;
  /// Flat index of the leaf output behind any output port of the tree (a diagram's is followed in).
  int FlatOutputIndex(const OutputPortBase& port) const;

 private:
  void CollectLeaves(const System& system);
  Source ResolveInput(const InputPortBase& port) const;
  const OutputPortBase& ResolveOutput(const OutputPortBase& port) const;
  void SortOutputs();
  void ScheduleUpdates();

  const System* root_;
  std::vector<Leaf> leaves_;
  std::vector<const OutputPortBase*> outputs_;
  std::vector<int> output_leaf_;
  std::vector<int> eval_order_;
  std::vector<int> eval_rank_;
  std::vector<int> continuous_eval_order_;
  std::vector<int> derivative_eval_order_;
  std::vector<int> continuous_leaves_;
  std::vector<Update> updates_;
  std::vector<Publish> publishes_;
  std::vector<EventGroup> groups_;
  std::vector<int> root_output_sources_;
  std::unordered_map<const System*, int> leaf_index_;
  int num_xc_ = 0, num_xd_ = 0, num_cache_ = 0, num_p_ = 0, num_inputs_ = 0;
};

}  // namespace forcesync::systems
