#include "emulation/world_stepper.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "systems/framework/leaf_system.h"
#include "systems/framework/schedule.h"

namespace forcesync::emulation {
namespace {

template <typename Grid>
void CollectEventGrids(const systems::System& system, std::vector<Grid>* grids) {
  if (system.is_diagram()) {
    const auto& diagram = static_cast<const systems::Diagram&>(system);
    for (int i = 0; i < diagram.num_subsystems(); ++i)
      CollectEventGrids(diagram.subsystem(i), grids);
    return;
  }
  const auto& leaf = static_cast<const systems::LeafSystem&>(system);
  for (const auto& u : leaf.periodic_updates()) grids->push_back({u.period, u.offset});
  for (const auto& p : leaf.periodic_publishes()) grids->push_back({p.period, p.offset});
}

}  // namespace

WorldStepper::WorldStepper(const systems::Diagram& world, std::unique_ptr<systems::Context> context,
                           const systems::SimulatorConfig& simulator)
    : simulator_(std::make_unique<systems::Simulator>(world, std::move(context), simulator)) {
  CollectEventGrids(world, &grids_);
  simulator_->Initialize();
  simulator_->context().EvalOutputs();
}

WorldStepper::~WorldStepper() = default;

void WorldStepper::CheckStep(double dt_s, const char* who) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw std::invalid_argument(std::string(who) + "::Step: dt = " + std::to_string(dt_s) +
                                " s; it must be finite and > 0");
}

void WorldStepper::Advance(double dt_s, const char* who) {
  CheckStep(dt_s, who);
  if (!status_.ok()) return;
  target_time_ = SnapToSchedule(target_time_ + dt_s);
  const systems::SimulationStatus s = simulator_->AdvancePendingTo(target_time_);
  if (!s.ok()) status_ = s;
}

double WorldStepper::SnapToSchedule(double t) const {
  // FirstScheduledIndex gives the first instant at or after t; one a few ulps before t is the
  // instant before that.
  for (const EventGrid& g : grids_) {
    const long k = systems::FirstScheduledIndex(g.offset, g.period, t, false);
    for (const long j : {k - 1, k}) {
      if (j < 0) continue;
      const double tick = g.offset + static_cast<double>(j) * g.period;
      if (systems::SameInstant(tick, t)) return tick;
    }
  }
  return t;
}

}  // namespace forcesync::emulation
