#pragma once

#include <initializer_list>
#include <vector>

namespace forcesync::systems {

/// Which input ports an output port reads directly at the same instant (direct feedthrough).
/// Diagram::Build() uses it to find algebraic loops and the evaluation order; an output that reads
/// only state must say None(), or it will be taken to close loops it does not close.
class Feedthrough {
 public:
  /// The output reads no input (it is a function of time, state and parameters only).
  static Feedthrough None() { return Feedthrough(false, {}); }
  /// The output may read every input of its block.
  static Feedthrough All() { return Feedthrough(true, {}); }
  /// The output reads exactly these input ports (indices of the block's own input ports).
  static Feedthrough On(std::initializer_list<int> inputs) { return Feedthrough(false, inputs); }
  static Feedthrough On(std::vector<int> inputs) { return Feedthrough(false, std::move(inputs)); }

  /// Declares that the output reads neither time nor continuous state (only inputs, discrete state
  /// and parameters), e.g. a controller's held command. Such outputs, and those computed from them,
  /// are not re-evaluated while the integrator runs between events, only at events. Without it an
  /// output is assumed to read time and continuous state (always correct, sometimes slower).
  Feedthrough TimeInvariant() const {
    Feedthrough f = *this;
    f.time_invariant_ = true;
    return f;
  }

  bool all() const { return all_; }
  bool time_invariant() const { return time_invariant_; }
  const std::vector<int>& inputs() const { return inputs_; }
  /// True if the output reads input `index`.
  bool Reads(int index) const {
    if (all_) return true;
    for (int i : inputs_)
      if (i == index) return true;
    return false;
  }

 private:
  Feedthrough(bool all, std::vector<int> inputs) : all_(all), inputs_(std::move(inputs)) {}
  bool all_;
  std::vector<int> inputs_;
  bool time_invariant_ = false;
};

}  // namespace forcesync::systems
