#pragma once

#include <algorithm>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "systems/framework/leaf_system.h"
#include "systems/primitives/signal_traits.h"

namespace forcesync::primitives {

using systems::Context;
using systems::Feedthrough;
using systems::InputPort;
using systems::LeafSystem;
using systems::OutputPort;

/// Fixed-length delay (discrete) of N ≥ 1 sample periods: at t_k = offset + k·period the input is
/// sampled, and from t_k on the output is the sample taken N periods earlier:
///   y(t) = u(t_{k−N})   for t_k ≤ t < t_{k+1},
/// with u(t_{j−N}) := memory[j] for the first N samples j = 0 … N−1 (and y = memory[0] before the
/// first sample). With N = 1 it is a unit delay z⁻¹ (a ZeroOrderHold is "N = 0").
///
///        ┌───────────┐
///   u ──▶│ DelayLine │──▶ y        u, y: T (double or fixed-size Eigen vector), one unit
///        └───────────┘
/// No direct feedthrough, so it breaks algebraic loops; the output is time-invariant (evaluated at
/// events only).
///
/// State (discrete, n = kSignalSize<T>): [ y (n) | ring buffer (N·n) | head (1) ]: a ring buffer
/// of the last N samples, its head (the slot of the oldest sample, an integer 0 … N−1 stored as a
/// double), and the current output. An update moves the oldest sample to y, writes the new sample
/// in its slot and advances the head: O(n) work, the buffer is never shifted or copied.
/// Initially the buffer holds `memory` (memory[0] in slot 0, head 0) and y = memory[0].
///
/// Parameters (fixed at construction): `period` [s] > 0, `offset` [s] ≥ 0, both finite; the
/// length N ≥ 1; the initial memory, one constant or N values, every component finite. Refused
/// otherwise with systems::ParameterError.
template <Signal T>
class DelayLine final : public LeafSystem {
 public:
  /// N samples of memory, all equal to `initial`.
  DelayLine(std::string name, double period, int length, const T& initial = SignalConstant<T>(0.0),
            double offset = 0.0)
      : DelayLine(name, period, Filled(name, length, initial), offset) {}

  /// N = memory.size() samples of memory, memory[0] the first to come out.
  DelayLine(std::string name, double period, std::vector<T> memory, double offset = 0.0)
      : LeafSystem(std::move(name)),
        period_(period),
        offset_(offset),
        length_(static_cast<int>(memory.size())) {
    const std::string label = internal::BlockLabel("DelayLine", this->name());
    systems::CheckPositive(label + ": period [s]", period);
    systems::CheckNonNegative(label + ": offset [s]", offset);
    CheckLength(this->name(), length_);
    for (int j = 0; j < length_; ++j)
      internal::CheckFiniteSignal(label, internal::Indexed("memory", j), memory[j]);

    head_index_ = kN * (length_ + 1);
    Eigen::VectorXd initial(head_index_ + 1);
    StoreSignal(memory[0], initial.data());
    for (int j = 0; j < length_; ++j) StoreSignal(memory[j], initial.data() + kN * (1 + j));
    initial[head_index_] = 0.0;

    u_ = DeclareInputPort<T>("u");
    DeclareDiscreteState(initial);
    DeclarePeriodicDiscreteUpdate(period, offset, [this](const Context& c, std::span<double> x) {
      const double h = x[head_index_];
      if (!(h >= 0 && h < length_))  // only if someone wrote a bad state by hand
        throw std::logic_error("DelayLine '" + path() + "': head index " + std::to_string(h) +
                               " in the discrete state is not in [0, " + std::to_string(length_) +
                               ")");
      const int head = static_cast<int>(h);
      double* slot = x.data() + kN * (1 + head);
      std::copy_n(slot, kN, x.data());      // y = the oldest sample
      StoreSignal(EvalInput(c, u_), slot);  // its slot takes the newest
      x[head_index_] = head + 1 == length_ ? 0.0 : head + 1.0;
    });
    y_ = DeclareOutputPort<T>(
        "y", [this](const Context& c, T* y) { *y = LoadSignal<T>(discrete_state(c).data()); },
        Feedthrough::None().TimeInvariant());
  }

  const InputPort<T>& get_input() const { return u_; }
  const OutputPort<T>& get_output() const { return y_; }
  double period() const { return period_; }
  double offset() const { return offset_; }
  /// N, the delay in sample periods.
  int length() const { return length_; }

 private:
  static constexpr int kN = kSignalSize<T>;
  static void CheckLength(const std::string& name, long length) {
    if (length < 1)
      internal::ThrowParameterError(internal::BlockLabel("DelayLine", name) + ": length N = " +
                                    std::to_string(length) + " is not allowed; it must be >= 1");
  }
  static std::vector<T> Filled(const std::string& name, int length, const T& initial) {
    CheckLength(name, length);
    return std::vector<T>(static_cast<size_t>(length), initial);
  }

  double period_, offset_;
  int length_;
  int head_index_ = 0;
  InputPort<T> u_;
  OutputPort<T> y_;
};

}  // namespace forcesync::primitives
