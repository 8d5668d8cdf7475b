#include "diagrams/perfect_tracking_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "control/measurement_sampler.h"
#include "diagrams/adapting_human.h"
#include "diagrams/arm_controller.h"
#include "diagrams/intention_source.h"
#include "diagrams/outer_loop.h"
#include "plants/human_limb.h"
#include "plants/two_link_arm_model.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/event_executor.h"
#include "systems/primitives/constant_source.h"

namespace forcesync::diagrams {

PerfectTrackingLoop BuildPerfectTrackingLoop(const ArmConfig& config) {
  config.Validate();
  PerfectTrackingLoop loop;
  loop.config = config;
  const double dt = config.loop.controller_period;
  const Eigen::Vector2d start =
      plants::TwoLinkArmModel(config.arm.parameters).ForwardKinematics(config.arm.initial_q);
  systems::DiagramBuilder b("perfect_tracking_" + config.loop.law);

  auto* servo = b.AddSystem<plants::PerfectTrackingAxis>("servo", start.x(), 0, start.y());
  loop.axis = servo;
  plants::HumanLimbParameters limb;
  limb.c_h = config.loop.human.c_h;
  limb.k_h = config.loop.human.k_h;
  limb.k1 = config.loop.human.k1;
  limb.k2 = config.loop.human.k2;
  auto* human = b.AddSystem<plants::HumanLimb>("human", limb);
  const systems::OutputPort<double> intention = AddAdaptingHuman(
      b, config.loop.human.adaptation_rate, AddIntentionSource(b, config.Intention()),
      ScalarSignal::Of(servo->get_tip_position_output(), 0));
  b.Connect(intention, human->get_intention_input());
  b.Connect(servo->get_tip_position_output(), human->get_tip_position_input());
  b.Connect(servo->get_tip_velocity_output(), human->get_tip_velocity_input());

  auto* sensor = b.AddSystem<control::MeasurementSampler>("sensor", 0, dt);
  auto* joints = b.AddSystem<primitives::ConstantSource<Eigen::Vector4d>>(
      "joint_state", Eigen::Vector4d::Zero());  // no arm: the sampler's joint input is unused
  b.Connect(human->get_force_output(), sensor->get_force_input());
  b.Connect(servo->get_tip_position_output(), sensor->get_tip_position_input());
  b.Connect(servo->get_tip_velocity_output(), sensor->get_tip_velocity_input());
  b.Connect(joints->get_output(), sensor->get_joint_state_input());

  const OuterLoopPorts law =
      AddOuterLoop(b, ArmOuterLoopSettings(config), sensor->get_force_output(),
                   sensor->get_x_output(), sensor->get_xdot_output());

  loop.force = human->get_force_output();
  loop.intention = intention;
  loop.command = law.x_d;
  loop.tip_position = servo->get_tip_position_output();
  loop.estimate = law.estimate;
  const systems::System* estimator = nullptr;
  loop.diagram = b.Build();
  if (law.estimate.valid()) {
    try {
      estimator = &loop.diagram->GetSubsystemByName("estimator");
    } catch (const systems::DiagramError&) {
      estimator = nullptr;  // a user's law named its block otherwise: V1 only
    }
  }

  LoopSignals& s = loop.signals;
  s.force = loop.force;
  s.measured_force = loop.force;
  s.position = ScalarSignal::Of(loop.tip_position, 0);
  s.command = loop.command;
  s.rest_position = law.x0;
  s.filtered_force = law.f_filtered;
  s.intention = loop.intention;
  s.estimate = loop.estimate;
  s.estimator = estimator;
  s.sampled_force = sensor->get_force_output();
  s.sampled_x = sensor->get_x_output();
  s.sampled_xdot = sensor->get_xdot_output();
  s.held_signals = true;
  return loop;
}

namespace {

constexpr int kMaxSecantIterations = 30;
constexpr double kTrackingTolerance = 1e-12;  // [m]

}  // namespace

PerfectTrackingResult RunPerfectTrackingCase(const ArmConfig& config) {
  if (config.loop.human.adaptation_rate > 0.0)
    throw std::invalid_argument(
        "RunPerfectTrackingCase: human.adaptation_rate = " +
        std::to_string(config.loop.human.adaptation_rate) +
        " is not supported by the idealised loop (an adapting human has continuous state, which "
        "its tick-by-tick driver does not integrate); allowed: 0");
  PerfectTrackingLoop loop = BuildPerfectTrackingLoop(config);
  StabilityMonitors monitors(*loop.diagram, loop.signals, config);
  const double dt = config.loop.controller_period;
  const double t_final = config.EffectiveDuration();
  const long ticks = std::lround(std::floor(t_final / dt + 1e-9));
  PerfectTrackingResult result;

  // One whole run; `first_pass` feeds Theorem 3's fit instead of the monitors.
  auto run = [&](bool first_pass) {
    systems::SimulationStatus status;
    auto context = loop.diagram->CreateDefaultContext();
    auto trial = context->Clone();
    systems::EventExecutor executor(context.get()), trial_executor(trial.get());
    double x_prev = context->GetDiscreteState(*loop.axis)[0];
    auto place = [&](systems::Context& c, double x) {
      c.SetDiscreteState(*loop.axis, Eigen::Vector2d(x, (x - x_prev) / dt));
    };
    // x_d,k(x) − x, the tick run on a copy of the state before it.
    auto residual = [&](double x, double t) {
      trial->SetFrom(*context);
      place(*trial, x);
      trial_executor.Reset();
      if (!trial_executor.Tick(t).ok) return std::numeric_limits<double>::quiet_NaN();
      return trial->GetOutput(loop.command) - x;
    };
    for (long k = 0; k <= ticks; ++k) {
      const double t = static_cast<double>(k) * dt;
      double x0 = x_prev, g0 = residual(x0, t);
      double x1 = x_prev + 1e-6, g1 = residual(x1, t);
      int iterations = 0;
      while (std::isfinite(g1) && std::abs(g1) > kTrackingTolerance &&
             iterations < kMaxSecantIterations && g1 != g0) {
        const double x2 = x1 - g1 * (x1 - x0) / (g1 - g0);
        x0 = x1;
        g0 = g1;
        x1 = x2;
        g1 = residual(x1, t);
        ++iterations;
      }
      if (!(std::abs(g1) <= std::abs(g0)) && std::isfinite(g0)) {
        x1 = x0;  // a sign switch of an sgn term: keep the better of the last two
        g1 = g0;
      }
      if (std::isfinite(g1))
        result.max_tracking_residual = std::max(result.max_tracking_residual, std::abs(g1));
      result.max_iterations = std::max(result.max_iterations, iterations);
      place(*context, x1);
      executor.Reset();
      const systems::EventStatus e = executor.Tick(t);
      status.time = t;
      if (!e.ok) {
        status.outcome = systems::SimulationStatus::Outcome::kNonFinite;
        status.block = e.block;
        status.port = e.port;
        status.message = e.message;
        return std::pair{status, std::move(context)};
      }
      if (first_pass) {
        monitors.FirstPassSample(*context);
      } else {
        const systems::MonitorDecision d = monitors(*context);
        if (d.stop) {
          status.outcome = systems::SimulationStatus::Outcome::kStoppedByMonitor;
          status.message = d.reason;
          return std::pair{status, std::move(context)};
        }
      }
      x_prev = x1;
    }
    return std::pair{status, std::move(context)};
  };

  monitors.Start(0.0, t_final);
  if (monitors.NeedsFirstPass()) {
    run(true);
    monitors.FinishFirstPass();
  }
  auto [status, context] = run(false);
  result.status = status;
  result.stability = monitors.Report();
  result.final_force = context->GetOutput(loop.force);
  result.final_x = context->GetOutput(loop.tip_position)[0];
  return result;
}

}  // namespace forcesync::diagrams
