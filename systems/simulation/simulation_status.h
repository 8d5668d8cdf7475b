#pragma once

#include <string>

namespace forcesync::systems {

/// How a Simulator::AdvanceTo call ended. On anything but kReachedEnd the context holds the last
/// good instant and everything logged so far is kept.
struct SimulationStatus {
  enum class Outcome {
    kReachedEnd,         ///< the requested final time was reached
    kStoppedByMonitor,   ///< a monitor asked to stop; `message` is its reason
    kNonFinite,          ///< a NaN or Inf appeared; `block` and `port` say where
    kIntegratorFailure,  ///< the integrator gave up (step size underflow, too many steps, …)
    kBlockError,  ///< a block threw during the run (e.g. an unreachable IK target); `message`
  };
  Outcome outcome = Outcome::kReachedEnd;
  double time = 0.0;    ///< [s] when the run ended
  std::string message;  ///< one line for a person
  std::string block;    ///< path of the block at fault (kNonFinite)
  std::string port;     ///< its port's name, or "derivatives" / "discrete state" (kNonFinite)

  bool ok() const { return outcome == Outcome::kReachedEnd; }
};

}  // namespace forcesync::systems
