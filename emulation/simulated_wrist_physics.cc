#include "emulation/simulated_wrist_physics.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "diagrams/wrist_controller.h"
#include "diagrams/wrist_world.h"
#include "emulation/rig_physics.h"
#include "systems/framework/diagram.h"

namespace forcesync::emulation {

using devices::DriveDemand;
using devices::DriveMeasurement;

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

  auto context = world_->CreateDefaultContext();
  context->FixInputPort(kind_, plants::Epos2DemandKind::kPowerOff);
  context->FixInputPort(setpoint_, 0.0);
  systems::SimulatorConfig sim;
  sim.integrator = config_.loop.integrator;
  sim.settings = config_.loop.settings;
  stepper_ = std::make_unique<WorldStepper>(*world_, std::move(context), sim);
  ReadOutputs();
}

SimulatedWristPhysics::~SimulatedWristPhysics() = default;

void SimulatedWristPhysics::Step(const DriveDemand& demand, double dt_s) {
  WorldStepper::CheckStep(dt_s, "SimulatedWristPhysics");
  state_.demand = demand;
  if (!started_ || !stepper_->status().ok()) return;
  systems::Context& c = stepper_->context();
  c.FixInputPort(kind_, DemandKindOf(demand.kind));
  // A non-finite setpoint would poison the world; the drive never sends one (it refuses them), so
  // one here is a power stage without a setpoint: nothing demanded.
  c.FixInputPort(setpoint_, std::isfinite(demand.value) ? demand.value : 0.0);
  stepper_->Advance(dt_s, "SimulatedWristPhysics");
  ReadOutputs();
}

DriveMeasurement SimulatedWristPhysics::Measure() const {
  return {state_.angle, state_.angular_velocity, state_.motor_current};
}

void SimulatedWristPhysics::ReadOutputs() {
  const systems::Context& c = stepper_->context();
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
