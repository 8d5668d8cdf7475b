#include "diagrams/closed_loop.h"

#include "systems/framework/abstract_value.h"
#include "systems/framework/feedback_loop.h"

namespace forcesync::diagrams {

double ScalarSignalReader::Read(const systems::Context& context) {
  if (&context != context_) {
    if (signal_.scalar.valid()) {
      value_ =
          &static_cast<const systems::Value<double>&>(context.OutputValue(signal_.scalar.base()))
               .value;
    } else {
      const Eigen::Vector2d& v = static_cast<const systems::Value<Eigen::Vector2d>&>(
                                     context.OutputValue(signal_.planar.base()))
                                     .value;
      value_ = v.data() + signal_.component;
    }
    context_ = &context;
  }
  return *value_;
}

bool HasOutput(const systems::System& s, const std::string& name) {
  for (int i = 0; i < s.num_output_ports(); ++i)
    if (s.output_port(i).name() == name) return true;
  return false;
}

systems::OutputPort<double> OptionalOutput(const systems::System& s, const std::string& name) {
  return HasOutput(s, name) ? s.GetOutputPort<double>(name) : systems::OutputPort<double>();
}

ClosedLoop CloseLoop(std::string name, std::unique_ptr<systems::Diagram> controller,
                     std::unique_ptr<systems::Diagram> world) {
  if (!controller) throw systems::DiagramError("the controller factory returned no diagram");
  if (!world) throw systems::DiagramError("the world factory returned no diagram");
  ClosedLoop loop;
  loop.controller = controller.get();
  loop.world = world.get();
  loop.diagram =
      systems::BuildFeedbackLoop(std::move(name), std::move(controller), std::move(world));
  const systems::Diagram& c = *loop.controller;
  LoopSignals& s = loop.signals;
  s.filtered_force = c.GetOutputPort<double>(controller_ports::kFilteredForce);
  s.rest_position = c.GetOutputPort<double>(controller_ports::kRestPosition);
  s.command = c.GetOutputPort<double>(controller_ports::kCommand);
  if (HasOutput(c, controller_ports::kEstimate))
    s.estimate = c.GetOutputPort<control::IntentionEstimate>(controller_ports::kEstimate);
  s.sampled_force = OptionalOutput(c, controller_ports::kSampledForce);
  s.sampled_x = OptionalOutput(c, controller_ports::kSampledX);
  s.sampled_xdot = OptionalOutput(c, controller_ports::kSampledXdot);
  for (int i = 0; i < c.num_subsystems(); ++i)
    if (c.subsystem(i).name() == "estimator" && s.estimate.valid()) s.estimator = &c.subsystem(i);
  return loop;
}

}  // namespace forcesync::diagrams
