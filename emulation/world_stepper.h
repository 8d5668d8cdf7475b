#pragma once

#include <memory>
#include <vector>

#include "systems/framework/context.h"
#include "systems/framework/diagram.h"
#include "systems/simulation/simulation_status.h"
#include "systems/simulation/simulator.h"

namespace forcesync::emulation {

/// Advances a simulated world (a Diagram with periodic blocks) against an emulator's clock in the
/// steps its drives hand over, without drifting off the world's own tick grid: what
/// SimulatedWristPhysics and SimulatedArmPhysics step their worlds with.
///
/// Advance(dt) moves the world from t to t + dt with the events due at t + dt left pending
/// (Simulator::AdvancePendingTo), so a tick on a step's end runs with the next step's inputs: the
/// inputs fixed for [t, t + dt) are what every tick in that interval reads. The step's end is
/// summed, so after many steps it is some ulps off the tick it means (k·T as the world's schedule
/// computes it); an end within systems::SameInstant of one of the world's scheduled instants (every
/// periodic update and publish of its leaf blocks) is taken to be that instant exactly.
///
/// State: the world's Context (in the Simulator) and the target time. A step the simulator cannot
/// complete (a NaN, a failing integrator) latches: status() tells why, the world stays at its last
/// good instant and later steps do nothing. Advance() allocates nothing.
class WorldStepper {
 public:
  /// `world` must outlive the stepper; `context` is its context with the inputs fixed. The
  /// simulator is initialised and the outputs evaluated at t = 0.
  WorldStepper(const systems::Diagram& world, std::unique_ptr<systems::Context> context,
               const systems::SimulatorConfig& simulator);
  ~WorldStepper();
  WorldStepper(const WorldStepper&) = delete;
  WorldStepper& operator=(const WorldStepper&) = delete;

  /// dt_s finite and > 0 (std::invalid_argument otherwise, naming `who`).
  void Advance(double dt_s, const char* who);
  /// The check of Advance() alone: std::invalid_argument "WHO::Step: dt = … s; …".
  static void CheckStep(double dt_s, const char* who);
  systems::Context& context() { return simulator_->context(); }
  const systems::Context& context() const { return simulator_->context(); }
  /// ok() unless a step failed.
  const systems::SimulationStatus& status() const { return status_; }

 private:
  /// t, or the world's scheduled instant that is systems::SameInstant with it.
  double SnapToSchedule(double t) const;

  /// The (period, offset) of every periodic event of the world's blocks.
  struct EventGrid {
    double period, offset;
  };

  std::unique_ptr<systems::Simulator> simulator_;
  std::vector<EventGrid> grids_;
  double target_time_ = 0.0;
  systems::SimulationStatus status_;
};

}  // namespace forcesync::emulation
