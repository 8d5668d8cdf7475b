#pragma once

#include "diagrams/closed_loop.h"
#include "systems/framework/output_port.h"

namespace forcesync::systems {
class DiagramBuilder;
}  // namespace forcesync::systems

namespace forcesync::diagrams {

/// Puts a human who adapts between the scenario's intention and the limb: with `rate` > 0 [1/s],
/// adds plants::AdaptingIntention "adapting_intention" (x_h pulled towards the robot's position
/// at that rate) fed by `nominal` and `position` (for a planar signal, the component the human
/// acts along, split off by a primitives::Demux "adapting_position"), and returns its x_h;
/// otherwise returns `nominal` (the paper's fixed intention, nothing added).
systems::OutputPort<double> AddAdaptingHuman(systems::DiagramBuilder& builder, double rate,
                                             const systems::OutputPort<double>& nominal,
                                             const ScalarSignal& position);

}  // namespace forcesync::diagrams
