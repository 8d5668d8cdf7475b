#pragma once

#include <functional>
#include <string>

namespace forcesync::systems {

class Context;

/// What a monitor tells the simulator after a step or an event: go on, or stop with a reason.
struct MonitorDecision {
  bool stop = false;
  std::string reason;
  static MonitorDecision Continue() { return {}; }
  static MonitorDecision Stop(std::string why) { return {true, std::move(why)}; }
};

/// A hook the Simulator calls after every integrator step and after every discrete event, with the
/// context at that instant and all outputs evaluated. It may record (Lyapunov functions, L2 norms)
/// and it may stop the run. It must not change the context.
using Monitor = std::function<MonitorDecision(const Context&)>;

}  // namespace forcesync::systems
