// The arm controller as a diagram of its own: ticked through the public stepping API against
// recorded measurements it computes exactly the commands it computed in the closed loop, with a
// publish of the same tick seeing them; the same controller runs against a second, stand-in world;
// loops are built and run in parallel threads without sharing anything.

#include "diagrams/arm_controller.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "control/two_link_kinematics.h"
#include "rigs/arm_rig.h"
#include "study/loop_run.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/event_executor.h"
#include "systems/framework/leaf_system.h"
#include "systems/simulation/simulator.h"

namespace forcesync::diagrams {
namespace {

const rigs::ArmRig kArm;

/// Stands where a hardware block would: its publish records the command of each tick.
class CommandRecorder final : public systems::LeafSystem {
 public:
  CommandRecorder(double period, std::vector<Eigen::Vector2d>* sent)
      : LeafSystem("drive"), sent_(sent) {
    torque_ = DeclareInputPort<Eigen::Vector2d>(arm_ports::kJointTorque);
    DeclarePeriodicPublish(period, 0.0, &CommandRecorder::Send);
  }
  void Send(const systems::Context& c) const { sent_->push_back(EvalInput(c, torque_)); }
  systems::InputPort<Eigen::Vector2d> torque_;

 private:
  std::vector<Eigen::Vector2d>* sent_;
};

TEST(ArmControllerTest, TickedThroughTheEventExecutorItMatchesTheSimulatorsTicks) {
  ArmConfig config;
  config.loop.scenario = Scenario::kPeriodic;
  config.loop.law = "nn";
  config.arm.backend = plants::ArmBackend::kClosedForm;
  const int ticks = 1500;
  const double dt = config.loop.controller_period;

  // The closed loop, logging what crosses the boundary at every tick.
  const ClosedLoop loop = kArm.BuildLoop(config);
  systems::Simulator simulator(*loop.diagram);
  systems::Logger log(dt);
  const systems::Diagram& w = *loop.world;
  log.AddPort(w.GetOutputPort<double>(arm_ports::kInteractionForce), "f");
  log.AddPort(w.GetOutputPort<Eigen::Vector2d>(arm_ports::kTipPosition), "X");
  log.AddPort(w.GetOutputPort<Eigen::Vector2d>(arm_ports::kTipVelocity), "V");
  log.AddPort(w.GetOutputPort<Eigen::Vector4d>(arm_ports::kJointState), "q");
  log.AddPort(loop.controller->GetOutputPort<Eigen::Vector2d>(arm_ports::kJointTorque), "u");
  simulator.AddLogger(&log);
  ASSERT_TRUE(simulator.AdvanceTo((ticks - 1) * dt).ok());
  ASSERT_EQ(log.num_rows(), ticks);

  // The same controller alone, its command published to a recorder, ticked by hand.
  std::vector<Eigen::Vector2d> sent;
  systems::DiagramBuilder b("rig");
  auto* controller = b.AddSystem(BuildArmController(config));
  auto* drive = b.AddSystem<CommandRecorder>(dt, &sent);
  b.Connect(controller->GetOutputPort<Eigen::Vector2d>(arm_ports::kJointTorque), drive->torque_);
  const auto f = b.ExportInput(controller->GetInputPort<double>(arm_ports::kInteractionForce), "f");
  const auto X =
      b.ExportInput(controller->GetInputPort<Eigen::Vector2d>(arm_ports::kTipPosition), "X");
  const auto V =
      b.ExportInput(controller->GetInputPort<Eigen::Vector2d>(arm_ports::kTipVelocity), "V");
  const auto q =
      b.ExportInput(controller->GetInputPort<Eigen::Vector4d>(arm_ports::kJointState), "q");
  const auto rig = b.Build();
  auto context = rig->CreateDefaultContext();
  systems::EventExecutor executor(context.get());
  const auto torque = controller->GetOutputPort<Eigen::Vector2d>(arm_ports::kJointTorque);
  for (int k = 0; k < ticks; ++k) {
    context->FixInputPort(f, log.at(k, 1));
    context->FixInputPort(X, Eigen::Vector2d(log.at(k, 2), log.at(k, 3)));
    context->FixInputPort(V, Eigen::Vector2d(log.at(k, 4), log.at(k, 5)));
    context->FixInputPort(q,
                          Eigen::Vector4d(log.at(k, 6), log.at(k, 7), log.at(k, 8), log.at(k, 9)));
    const systems::EventStatus s = executor.Tick(k * dt);
    ASSERT_TRUE(s.ok) << s.message;
    const Eigen::Vector2d u(log.at(k, 10), log.at(k, 11));
    ASSERT_EQ(context->GetOutput(torque), u) << "tick " << k;
    ASSERT_EQ(sent.size(), static_cast<size_t>(k + 1));
    ASSERT_EQ(sent.back(), u) << "the publish of tick " << k << " did not send its command";
  }
}

/// A stand-in world with the arm's boundary: the arm's kinematics, but two decoupled joints of
/// inertia 0.05 kg m² with viscous friction instead of the coupled dynamics (3), and a spring
/// human (no δ) on x. Only the boundary is the paper arm's.
std::unique_ptr<systems::Diagram> StandInWorld(const ArmConfig& config) {
  class DecoupledArm final : public systems::LeafSystem {
   public:
    DecoupledArm(const ArmConfig& config)
        : LeafSystem("decoupled_arm"),
          kinematics_({config.arm.parameters.l1, config.arm.parameters.l2}, "stand-in: "),
          k_h_(config.loop.human.k_h),
          x_h_(config.target) {
      torque_ = DeclareInputPort<Eigen::Vector2d>(arm_ports::kJointTorque);
      DeclareContinuousState((Eigen::VectorXd(4) << config.arm.initial_q, 0, 0).finished(),
                             {"q1", "q2", "q1dot", "q2dot"});
      const auto none = systems::Feedthrough::None();
      DeclareOutputPort<double>(arm_ports::kInteractionForce, &DecoupledArm::CalcForce, none);
      DeclareOutputPort<double>("true_force", &DecoupledArm::CalcForce, none);
      DeclareOutputPort<double>("intention", &DecoupledArm::CalcIntention, none);
      DeclareOutputPort<Eigen::Vector2d>(arm_ports::kTipPosition, &DecoupledArm::CalcTip, none);
      DeclareOutputPort<Eigen::Vector2d>(arm_ports::kTipVelocity, &DecoupledArm::CalcTipVelocity,
                                         none);
      DeclareOutputPort<Eigen::Vector4d>(arm_ports::kJointState, &DecoupledArm::CalcJointState,
                                         none);
    }
    void DoCalcTimeDerivatives(const systems::Context& c, std::span<double> d) const override {
      const auto x = continuous_state(c);
      const Eigen::Vector2d q(x[0], x[1]);
      double f;
      CalcForce(c, &f);
      // The human pushes the tip with −f along x (the paper's sign).
      const Eigen::Vector2d push = kinematics_.JacobianTransposeTimes(
          control::TwoLinkKinematics::TrigOf(q), Eigen::Vector2d(-f, 0.0));
      const Eigen::Vector2d& u = EvalInput(c, torque_);
      d[0] = x[2];
      d[1] = x[3];
      d[2] = (u[0] + push[0] - 0.1 * x[2]) / 0.05;
      d[3] = (u[1] + push[1] - 0.1 * x[3]) / 0.05;
    }
    void CalcForce(const systems::Context& c, double* f) const {
      Eigen::Vector2d X;
      CalcTip(c, &X);
      Eigen::Vector2d V;
      CalcTipVelocity(c, &V);
      *f = V[0] + k_h_ * (X[0] - x_h_);
    }
    void CalcIntention(const systems::Context&, double* x) const { *x = x_h_; }
    void CalcTip(const systems::Context& c, Eigen::Vector2d* p) const {
      const auto x = continuous_state(c);
      *p = kinematics_.ForwardKinematics(control::TwoLinkKinematics::TrigOf({x[0], x[1]}));
    }
    void CalcTipVelocity(const systems::Context& c, Eigen::Vector2d* v) const {
      const auto x = continuous_state(c);
      *v = kinematics_.Jacobian(control::TwoLinkKinematics::TrigOf({x[0], x[1]})) *
           Eigen::Vector2d(x[2], x[3]);
    }
    void CalcJointState(const systems::Context& c, Eigen::Vector4d* s) const {
      const auto x = continuous_state(c);
      *s = Eigen::Vector4d(x[0], x[1], x[2], x[3]);
    }
    systems::InputPort<Eigen::Vector2d> torque_;

   private:
    control::TwoLinkKinematics kinematics_;
    double k_h_, x_h_;
  };
  systems::DiagramBuilder w("world");
  auto* arm = w.AddSystem<DecoupledArm>(config);
  w.ExportInput(arm->torque_, arm_ports::kJointTorque);
  for (int i = 0; i < arm->num_output_ports(); ++i)
    w.ExportOutputBase(arm->output_port(i), arm->output_port(i).name());
  return w.Build();
}

TEST(ArmControllerTest, TheSameControllerRunsAgainstTwoWorlds) {
  ArmConfig config;
  config.loop.duration = 2.0;
  config.arm.backend = plants::ArmBackend::kClosedForm;
  const ClosedLoop arm = kArm.BuildLoop(config);
  const ClosedLoop stand_in = kArm.BuildLoopWith(config, StandInWorld(config));
  // Only the world differs: the controllers are built by the same function, block for block.
  ASSERT_EQ(arm.controller->num_subsystems(), stand_in.controller->num_subsystems());
  for (int i = 0; i < arm.controller->num_subsystems(); ++i)
    EXPECT_EQ(arm.controller->subsystem(i).name(), stand_in.controller->subsystem(i).name());
  EXPECT_NE(arm.world->subsystem(0).name(), stand_in.world->subsystem(0).name());
  for (const ClosedLoop* loop : {&arm, &stand_in}) {
    systems::Simulator simulator(*loop->diagram);
    systems::Logger log(1e-2);
    kArm.AddTrajectoryColumns(*loop, config, &log);
    simulator.AddLogger(&log);
    const systems::SimulationStatus s = simulator.AdvanceTo(config.loop.duration);
    ASSERT_TRUE(s.ok()) << loop->world->subsystem(0).name() << ": " << s.message;
    const std::vector<double> f = log.Column("f");
    EXPECT_LT(std::abs(f.back()), std::abs(f.front()))
        << "the controller should reduce the force in " << loop->world->subsystem(0).name();
  }
}

TEST(ArmControllerTest, AWorldWithoutTheBoundaryIsRefusedNamingThePorts) {
  systems::DiagramBuilder b("world");
  try {
    kArm.BuildLoopWith(ArmConfig{}, b.Build());
    FAIL();
  } catch (const systems::DiagramError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("interaction_force"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("joint_state"));
  }
}

TEST(ArmControllerTest, LoopsBuiltAndRunInParallelThreadsGiveTheSequentialResults) {
  std::vector<ArmConfig> configs;
  for (const char* law : {"impedance", "adaptive", "learning", "nn"}) {
    ArmConfig config;
    config.loop.scenario = Scenario::kPeriodic;
    config.loop.law = law;
    config.loop.duration = 1.0;
    configs.push_back(config);  // Simbody arm: one SimTK system per loop
  }
  std::vector<double> sequential, parallel(configs.size());
  for (const ArmConfig& config : configs)
    sequential.push_back(study::RunLoop(kArm, config).force.rms);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < configs.size(); ++i)
    threads.emplace_back([&, i] { parallel[i] = study::RunLoop(kArm, configs[i]).force.rms; });
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < configs.size(); ++i) EXPECT_EQ(parallel[i], sequential[i]) << i;
}

}  // namespace
}  // namespace forcesync::diagrams
