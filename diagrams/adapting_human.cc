#include "diagrams/adapting_human.h"

#include "plants/adapting_intention.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/demux.h"

namespace forcesync::diagrams {

systems::OutputPort<double> AddAdaptingHuman(systems::DiagramBuilder& b, double rate,
                                             const systems::OutputPort<double>& nominal,
                                             const ScalarSignal& position) {
  if (!(rate > 0.0)) return nominal;
  auto* human = b.AddSystem<plants::AdaptingIntention>("adapting_intention", rate);
  b.Connect(nominal, human->get_nominal_input());
  if (position.scalar.valid()) {
    b.Connect(position.scalar, human->get_position_input());
  } else {
    auto* split = b.AddSystem<primitives::Demux<double, double>>("adapting_position");
    b.Connect(position.planar, split->get_input());
    b.Connect(position.component == 0 ? split->get_output<0>() : split->get_output<1>(),
              human->get_position_input());
  }
  return human->get_intention_output();
}

}  // namespace forcesync::diagrams
