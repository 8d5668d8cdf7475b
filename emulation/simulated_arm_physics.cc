#include "emulation/simulated_arm_physics.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "config/usage_error.h"
#include "diagrams/arm_controller.h"
#include "diagrams/arm_world.h"
#include "diagrams/wrist_config.h"
#include "plants/two_link_arm_model.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/demux.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/mux.h"

namespace forcesync::emulation {

using devices::DriveDemand;
using devices::DriveMeasurement;

/// Node j's view of the arm: its steps and measurements go to joint j of the owner.
class SimulatedArmPhysics::Joint final : public devices::DrivePhysics {
 public:
  Joint(SimulatedArmPhysics& arm, int j) : arm_(arm), j_(j) {}
  void Step(const DriveDemand& demand, double dt_s) override { arm_.StepJoint(j_, demand, dt_s); }
  DriveMeasurement Measure() const override {
    const State& s = arm_.state_;
    return {s.q[j_], s.qdot[j_], s.current[j_]};
  }

 private:
  SimulatedArmPhysics& arm_;
  int j_;
};

namespace {

diagrams::ArmConfig ClosedFormArm(diagrams::ArmConfig arm) {
  arm.arm.backend = plants::ArmBackend::kClosedForm;
  return arm;
}

}  // namespace

SimulatedArmPhysics::SimulatedArmPhysics(const ArmEmulatorConfig& config) : config_(config) {
  config_.Validate();
  config_.arm = ClosedFormArm(config_.arm);
  const plants::TwoLinkArmModel model(config_.arm.arm.parameters);
  const Eigen::Matrix2d M = model.MassMatrix(config_.arm.arm.initial_q);

  systems::DiagramBuilder b("emulated_arm");
  auto* world = b.AddSystem(diagrams::BuildArmWorld(config_.arm));
  auto* state = b.AddSystem<primitives::Demux<double, double, double, double>>("joint_state");
  auto* torque = b.AddSystem<primitives::Mux<double, double>>("joint_torque");
  b.Connect(world->GetOutputPort<Eigen::Vector4d>(diagrams::arm_ports::kJointState),
            state->get_input());
  b.Connect(torque->get_output(),
            world->GetInputPort<Eigen::Vector2d>(diagrams::arm_ports::kJointTorque));
  const systems::OutputPort<double> q[2] = {state->get_output<0>(), state->get_output<1>()};
  const systems::OutputPort<double> qdot[2] = {state->get_output<2>(), state->get_output<3>()};
  const systems::InputPort<double> tau[2] = {torque->get_input<0>(), torque->get_input<1>()};
  for (int j = 0; j < 2; ++j) {
    const ArmEmulatorConfig::Joint& d = config_.joints[static_cast<std::size_t>(j)];
    const std::string n = std::to_string(j + 1);
    plants::Epos2MotionRegulatorSettings r = plants::Epos2MotionRegulatorSettings::Tuned(
        M(j, j), 0.0, d.TorquePerAmpere(), diagrams::WristConfig::kDefaultPositionBandwidth,
        diagrams::WristConfig::kDefaultVelocityBandwidth, d.current_limit);
    r.demand_kind_input = true;
    regulator_[static_cast<std::size_t>(j)] = r;
    auto* reg = b.AddSystem<plants::Epos2MotionRegulator>("regulator" + n, r);
    auto* gain =
        b.AddSystem<primitives::Gain<double>>("torque_per_ampere" + n, d.TorquePerAmpere());
    b.Connect(q[j], reg->get_angle_input());
    b.Connect(qdot[j], reg->get_angular_velocity_input());
    b.Connect(reg->get_current_demand_output(), gain->get_input());
    b.Connect(gain->get_output(), tau[j]);
    b.ExportInput(reg->get_setpoint_input(), "setpoint" + n);
    b.ExportInput(reg->get_demand_kind_input(), "demand_kind" + n);
    b.ExportOutput(reg->get_current_demand_output(), "current" + n);
  }
  b.ExportOutput(world->GetOutputPort<Eigen::Vector4d>(diagrams::arm_ports::kJointState),
                 diagrams::arm_ports::kJointState);
  b.ExportOutput(world->GetOutputPort<Eigen::Vector2d>(diagrams::arm_ports::kTipPosition),
                 diagrams::arm_ports::kTipPosition);
  b.ExportOutput(world->GetOutputPort<double>(diagrams::arm_ports::kInteractionForce),
                 diagrams::arm_ports::kInteractionForce);
  b.ExportOutput(world->GetOutputPort<double>("true_force"), "true_force");
  b.ExportOutput(world->GetOutputPort<double>("intention"), "intention");
  world_ = b.Build();

  for (int j = 0; j < 2; ++j) {
    const std::string n = std::to_string(j + 1);
    const auto k = static_cast<std::size_t>(j);
    setpoint_[k] = world_->GetInputPort<double>("setpoint" + n);
    kind_[k] = world_->GetInputPort<plants::Epos2DemandKind>("demand_kind" + n);
    current_[k] = world_->GetOutputPort<double>("current" + n);
    joints_[k] = std::make_unique<Joint>(*this, j);
  }
  joint_state_ = world_->GetOutputPort<Eigen::Vector4d>(diagrams::arm_ports::kJointState);
  tip_ = world_->GetOutputPort<Eigen::Vector2d>(diagrams::arm_ports::kTipPosition);
  force_ = world_->GetOutputPort<double>(diagrams::arm_ports::kInteractionForce);
  true_force_ = world_->GetOutputPort<double>("true_force");
  intention_ = world_->GetOutputPort<double>("intention");

  auto context = world_->CreateDefaultContext();
  for (std::size_t k = 0; k < 2; ++k) {
    context->FixInputPort(kind_[k], plants::Epos2DemandKind::kPowerOff);
    context->FixInputPort(setpoint_[k], 0.0);
  }
  systems::SimulatorConfig sim;
  sim.integrator = config_.arm.loop.integrator;
  sim.settings = config_.arm.loop.settings;
  stepper_ = std::make_unique<WorldStepper>(*world_, std::move(context), sim);
  ReadOutputs();
}

SimulatedArmPhysics::~SimulatedArmPhysics() = default;

devices::DrivePhysics& SimulatedArmPhysics::joint(int i) {
  if (i < 0 || i > 1)
    throw std::out_of_range("SimulatedArmPhysics: joint " + std::to_string(i) +
                            "; the arm has joints 0 and 1");
  return *joints_[static_cast<std::size_t>(i)];
}

void SimulatedArmPhysics::StepJoint(int j, const DriveDemand& demand, double dt_s) {
  WorldStepper::CheckStep(dt_s, "SimulatedArmPhysics");
  const auto k = static_cast<std::size_t>(j);
  state_.demand[k] = demand;
  if (!started_ || !stepper_->status().ok()) return;
  joint_time_[k] += dt_s;
  const double target = std::min(joint_time_[0], joint_time_[1]);
  if (!(target - world_time_ > 1e-12)) return;
  systems::Context& c = stepper_->context();
  for (std::size_t i = 0; i < 2; ++i) {
    const DriveDemand& d = state_.demand[i];
    c.FixInputPort(kind_[i], DemandKindOf(d.kind));
    // A non-finite setpoint (the drive never sends one) is a power stage without a setpoint.
    c.FixInputPort(setpoint_[i], std::isfinite(d.value) ? d.value : 0.0);
  }
  stepper_->Advance(target - world_time_, "SimulatedArmPhysics");
  world_time_ = target;
  ReadOutputs();
}

void SimulatedArmPhysics::ReadOutputs() {
  const systems::Context& c = stepper_->context();
  state_.time = c.time();
  const Eigen::Vector4d x = c.GetOutput(joint_state_);
  state_.q = x.head<2>();
  state_.qdot = x.tail<2>();
  state_.tip = c.GetOutput(tip_);
  state_.current = {c.GetOutput(current_[0]), c.GetOutput(current_[1])};
  state_.force = c.GetOutput(force_);
  state_.true_force = c.GetOutput(true_force_);
  state_.intention = c.GetOutput(intention_);
}

hardware::netft::NetFtWrench SimulatedArmPhysics::SensorWrench() const {
  // The hand pushes the arm with −f along the task's x (HumanLimb's force_on_robot). Before the
  // world starts nobody holds the handle (the master's tare is taken then): no force.
  Eigen::Vector2d F(started_ ? -state_.force : 0.0, 0.0);
  if (config_.frame == ArmSensorFrame::kLink2) {
    const double a = state_.q[0] + state_.q[1];
    F = Eigen::Vector2d(std::cos(a) * F.x() + std::sin(a) * F.y(),
                        -std::sin(a) * F.x() + std::cos(a) * F.y());
  }
  hardware::netft::NetFtWrench w;
  w.force_N[0] = F.x();
  w.force_N[1] = F.y();
  return w;
}

void SimulatedArmPhysics::LogStart(EmulatorEventLog::Line& line) const {
  line.Number("q1", state_.q[0])
      .Number("q2", state_.q[1])
      .Number("x", state_.tip.x())
      .Number("x_h", state_.intention);
}

void SimulatedArmPhysics::LogState(EmulatorEventLog::Line& line) const {
  line.Number("q1", state_.q[0])
      .Number("q2", state_.q[1])
      .Number("q1dot", state_.qdot[0])
      .Number("q2dot", state_.qdot[1])
      .Number("x", state_.tip.x())
      .Number("y", state_.tip.y())
      .Number("f", state_.force)
      .Number("f_true", state_.true_force)
      .Number("x_h", state_.intention)
      .Number("current1", state_.current[0])
      .Number("current2", state_.current[1])
      .Text("demand1", DemandName(state_.demand[0].kind))
      .Number("setpoint1", state_.demand[0].value)
      .Text("demand2", DemandName(state_.demand[1].kind))
      .Number("setpoint2", state_.demand[1].value);
}

void SimulatedArmPhysics::LogSensorLoad(EmulatorEventLog::Line& line) const {
  line.Number("f", state_.force);
}

void SimulatedArmPhysics::LogSensorAxes(EmulatorEventLog::Line& line) const {
  const hardware::netft::NetFtWrench w = SensorWrench();
  line.Number("fx", w.force_N[0]).Number("fy", w.force_N[1]);
}

std::span<const RigPhysics::LiveField> SimulatedArmPhysics::live_fields() const {
  static constexpr std::array<LiveField, 10> kFields = {{{"q1", "rad"},
                                                         {"q2", "rad"},
                                                         {"q1dot", "rad/s"},
                                                         {"q2dot", "rad/s"},
                                                         {"x", "m"},
                                                         {"f", "N"},
                                                         {"f_true", "N"},
                                                         {"x_h", "m"},
                                                         {"current1", "A"},
                                                         {"current2", "A"}}};
  return kFields;
}

void SimulatedArmPhysics::LiveValues(std::span<double> out) const {
  const double values[10] = {
      state_.q[0],  state_.q[1],       state_.qdot[0],   state_.qdot[1],    state_.tip.x(),
      state_.force, state_.true_force, state_.intention, state_.current[0], state_.current[1]};
  for (std::size_t i = 0; i < out.size() && i < 10; ++i) out[i] = values[i];
}

EmulatedRig ArmEmulatedRig(const ArmEmulatorConfig& config) {
  EmulatedRig rig;
  rig.name = "arm";
  try {
    rig.physics = std::make_unique<SimulatedArmPhysics>(config);
  } catch (const std::exception& e) {
    throw config::UsageError(std::string("the simulated arm: ") + e.what());
  }
  for (int j = 0; j < 2; ++j) {
    devices::Epos2EmulatorConfig node;
    node.node_id = config.joints[static_cast<std::size_t>(j)].node_id;
    node.units = config.UnitConfig(j);
    node.serial_number = static_cast<std::uint32_t>(j + 1);
    rig.nodes.push_back(node);
  }
  rig.shared = config;
  return rig;
}

}  // namespace forcesync::emulation
