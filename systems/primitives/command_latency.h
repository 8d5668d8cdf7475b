#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "systems/framework/leaf_system.h"

namespace forcesync::primitives {

/// A command applied a varying latency after each controller tick (discrete): the controller holds
/// u_k from t_k = k T on; the output switches to u_k at t_k + L_k and holds it until
/// t_{k+1} + L_{k+1}. The latency L_k is quantised up to the block's clock h (T a whole multiple of
/// h), the resolution at which a drive can take a command (the EPOS2's current cycle):
///
///        ┌────────────────┐
///   u ──▶│ CommandLatency │──▶ y        u, y: double, the command's unit
///        └────────────────┘
///
/// L_k is a function of k, never hidden state (a clone or a snapshot continues identically):
/// a constant `latency`, plus a uniform jitter in [−jitter, +jitter] drawn from (seed, k) by a
/// counter-based generator, clamped to [0, T − h]; or, given `sequence`, sequence[k mod n] (a
/// recorded run's latencies, repeated past their end), clamped likewise.
///
/// State (discrete, 1): the applied command "applied" (`initial` before t_0 + L_0). Updates at
/// every h from 0: at the one update of tick k's window with phase ≥ L_k it samples u. No direct
/// feedthrough (y is the state), output time-invariant. Parameters (fixed at construction):
/// `period` T > 0, `clock` h in (0, T] with T/h whole (to 1e-9), `latency` ≥ 0, `jitter` ≥ 0,
/// every sequence value finite and ≥ 0 [s]; refused otherwise with systems::ParameterError.
class CommandLatency final : public systems::LeafSystem {
 public:
  /// L_k = clamp(latency + jitter·(2 U_k − 1), 0, T − h), U_k uniform in [0, 1) from (seed, k).
  CommandLatency(std::string name, double period, double clock, double latency, double jitter,
                 std::uint64_t seed, double initial = 0.0);
  /// L_k = clamp(sequence[k mod n], 0, T − h); at least one value.
  CommandLatency(std::string name, double period, double clock, std::vector<double> sequence,
                 double initial = 0.0);

  const systems::InputPort<double>& get_input() const { return u_; }
  const systems::OutputPort<double>& get_output() const { return y_; }
  /// L_k quantised to the clock: the number of clock steps after t_k at which u_k is applied.
  int StepsOfTick(long k) const;
  /// L_k [s] as applied (StepsOfTick(k) · h).
  double LatencyOfTick(long k) const { return StepsOfTick(k) * clock_; }

 private:
  void Init(double initial);
  void Update(const systems::Context& c, std::span<double> applied) const;

  double period_, clock_, latency_ = 0.0, jitter_ = 0.0;
  std::uint64_t seed_ = 0;
  std::vector<double> sequence_;
  int steps_per_tick_ = 1;
  systems::InputPort<double> u_;
  systems::OutputPort<double> y_;
};

}  // namespace forcesync::primitives
