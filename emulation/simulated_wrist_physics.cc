#include "emulation/simulated_wrist_physics.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "diagrams/wrist_controller.h"
#include "diagrams/wrist_world.h"
#include "systems/framework/diagram.h"
#include "systems/framework/leaf_system.h"
#include "systems/framework/schedule.h"

namespace forcesync::emulation {

using devices::DriveDemand;
using devices::DriveMeasurement;

namespace {

plants::Epos2DemandKind KindOf(DriveDemand::Kind kind) {
  switch (kind) {
    case DriveDemand::Kind::kPosition:
      return plants::Epos2DemandKind::kPosition;
    case DriveDemand::Kind::kVelocity:
      return plants::Epos2DemandKind::kVelocity;
    case DriveDemand::Kind::kCurrent:
      return plants::Epos2DemandKind::kCurrent;
    case DriveDemand::Kind::kPowerOff:
      break;
  }
  return plants::Epos2DemandKind::kPowerOff;
}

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

SimulatedWristPhysics::SimulatedWristPhysics(const diagrams::WristConfig& config)
    : config_(config), world_(diagrams::BuildWristWorldWithDemandKind(config)) {
  setpoint_ = world_->GetInputPort<double>(diagrams::joint_ports::kDriveSetpoint);
  kind_ = world_->GetInputPort<plants::Epos2DemandKind>(diagrams::kDriveDemandKind);
  angle_ = world_->GetOutputPort<double>(diagrams::joint_ports::kAngle);
  velocity_ = world_->GetOutputPort<double>(diagrams::joint_ports::kAngularVelocity);
  current_ = world_->GetOutputPort<double>("motor_current");
  voltage_ = world_->GetOutputPort<double>("motor_voltage");
  current_demand_ = world_->GetOutputPort<double>("current_demand");
  sensor_torque_ = world_->GetOutputPort<double>(diagrams::joint_ports::kExternalTorque);
  true_torque_ = world_->GetOutputPort<double>("true_torque");
  intention_ = world_->GetOutputPort<double>("intention");

  CollectEventGrids(*world_, &grids_);

  auto context = world_->CreateDefaultContext();
  context->FixInputPort(kind_, plants::Epos2DemandKind::kPowerOff);
  context->FixInputPort(setpoint_, 0.0);
  systems::SimulatorConfig sim;
  sim.integrator = config_.loop.integrator;
  sim.settings = config_.loop.settings;
  simulator_ = std::make_unique<systems::Simulator>(*world_, std::move(context), sim);
  simulator_->Initialize();
  simulator_->context().EvalOutputs();
  ReadOutputs();
}

SimulatedWristPhysics::~SimulatedWristPhysics() = default;

void SimulatedWristPhysics::Step(const DriveDemand& demand, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw std::invalid_argument("SimulatedWristPhysics::Step: dt = " + std::to_string(dt_s) +
                                " s; it must be finite and > 0");
  state_.demand = demand;
  if (!started_ || !status_.ok()) return;
  systems::Context& c = simulator_->context();
  c.FixInputPort(kind_, KindOf(demand.kind));
  // A non-finite setpoint would poison the world; the drive never sends one (it refuses them), so
  // one here is a power stage without a setpoint: nothing demanded.
  c.FixInputPort(setpoint_, std::isfinite(demand.value) ? demand.value : 0.0);
  target_time_ = SnapToSchedule(target_time_ + dt_s);
  const systems::SimulationStatus s = simulator_->AdvancePendingTo(target_time_);
  if (!s.ok()) status_ = s;
  ReadOutputs();
}

double SimulatedWristPhysics::SnapToSchedule(double t) const {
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

DriveMeasurement SimulatedWristPhysics::Measure() const {
  return {state_.angle, state_.angular_velocity, state_.motor_current};
}

void SimulatedWristPhysics::ReadOutputs() {
  const systems::Context& c = simulator_->context();
  state_.time = c.time();
  state_.angle = c.GetOutput(angle_);
  state_.angular_velocity = c.GetOutput(velocity_);
  state_.motor_current = c.GetOutput(current_);
  state_.motor_voltage = c.GetOutput(voltage_);
  state_.current_demand = c.GetOutput(current_demand_);
  state_.sensor_torque = c.GetOutput(sensor_torque_);
  state_.true_torque = c.GetOutput(true_torque_);
  state_.intention = c.GetOutput(intention_);
}

}  // namespace forcesync::emulation
