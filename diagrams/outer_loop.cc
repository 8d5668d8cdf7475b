#include "diagrams/outer_loop.h"

#include <stdexcept>

#include "control/fixed_rest_position.h"
#include "control/impedance_filter.h"
#include "control/rest_position.h"
#include "diagrams/closed_loop.h"
#include "diagrams/rig_config.h"
#include "systems/framework/diagram_builder.h"

namespace forcesync::diagrams {

OuterLoopSettings OuterLoopSettingsOf(const RigConfig& config) {
  OuterLoopSettings s;
  s.m_d = config.loop.m_d;
  s.c_d = config.loop.c_d;
  s.g_d = config.loop.g_d;
  s.period = config.loop.controller_period;
  s.x_start = config.StartPosition();
  s.boundary_layer = config.loop.law_options.boundary_layer;
  s.law = &config.law();
  s.law_context = config.LawContextOf();
  return s;
}

OuterLoopPorts AddOuterLoop(systems::DiagramBuilder& b, const OuterLoopSettings& s,
                            const systems::OutputPort<double>& f,
                            const systems::OutputPort<double>& x,
                            const systems::OutputPort<double>& xdot) {
  OuterLoopPorts out;
  auto* filter =
      b.AddSystem<control::ImpedanceFilter<1>>("impedance_filter", s.m_d, s.c_d, s.g_d, s.period);
  b.Connect(f, filter->get_input());
  out.f_filtered = filter->get_output();
  if (s.law == nullptr || !s.law->has_estimator()) {
    auto* rest = b.AddSystem<control::FixedRestPosition>("rest_position", s.x_start, s.axis,
                                                         s.other_axis_value);
    b.Connect(filter->get_output(), rest->get_filtered_force_input());
    out.x0 = rest->get_rest_position_output();
    out.x_d = rest->get_command_output();
    out.X_d = rest->get_planar_command_output();
    return out;
  }
  control::LawContext context = s.law_context;
  context.period = s.period;
  context.initial.x_h_hat = s.x_start;
  const control::EstimatorPorts law = s.law->build(b, context);
  if (law.estimate == nullptr)
    throw std::invalid_argument("the intention law '" + s.law->name +
                                "' built no estimate output port");
  if (law.force) b.Connect(f, *law.force);
  if (law.x) b.Connect(x, *law.x);
  if (law.xdot) b.Connect(xdot, *law.xdot);
  if (law.filtered_force) b.Connect(filter->get_output(), *law.filtered_force);
  auto* rest = b.AddSystem<control::RestPosition>("rest_position", s.axis, s.other_axis_value,
                                                  s.boundary_layer);
  b.Connect(filter->get_output(), rest->get_filtered_force_input());
  b.Connect(*law.estimate, rest->get_estimate_input());
  b.Connect(f, rest->get_force_input());
  b.Connect(x, rest->get_x_input());
  b.Connect(xdot, rest->get_xdot_input());
  out.x0 = rest->get_rest_position_output();
  out.x_d = rest->get_command_output();
  out.X_d = rest->get_planar_command_output();
  out.estimate = *law.estimate;
  return out;
}

void ExportOuterLoopOutputs(systems::DiagramBuilder& b, const OuterLoopPorts& outer,
                            const systems::OutputPort<double>& f,
                            const systems::OutputPort<double>& x,
                            const systems::OutputPort<double>& xdot) {
  b.ExportOutput(outer.f_filtered, controller_ports::kFilteredForce);
  b.ExportOutput(outer.x0, controller_ports::kRestPosition);
  b.ExportOutput(outer.x_d, controller_ports::kCommand);
  if (outer.estimate.valid()) b.ExportOutput(outer.estimate, controller_ports::kEstimate);
  b.ExportOutput(f, controller_ports::kSampledForce);
  b.ExportOutput(x, controller_ports::kSampledX);
  b.ExportOutput(xdot, controller_ports::kSampledXdot);
}

}  // namespace forcesync::diagrams
