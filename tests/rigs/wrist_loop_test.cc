// The wrist's closed loop (WristRig::BuildLoop): its controller and world as two diagrams closed by
// port name, its trajectory, the same controller against a world written here, the drive modes,
// the integrators, the sensor model and a tick that allocates nothing.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <typeinfo>
#include <vector>

#include "diagrams/intention_source.h"
#include "diagrams/wrist_config.h"
#include "diagrams/wrist_controller.h"
#include "plants/joint_human_limb.h"
#include "rigs/wrist_rig.h"
#include "study/loop_run.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/simulation/simulator.h"
#include "tests/support/counting_allocator.h"

namespace forcesync::rigs {
namespace {

using diagrams::Scenario;
using diagrams::WristConfig;
namespace joint_ports = diagrams::joint_ports;

const WristRig kWrist;

// A world written here, as a user would for another joint: an ideal position drive (the angle
// follows the setpoint through a 300 rad/s first-order lag) and the same hand, exporting only the
// boundary (a robot knows no true torque, intention or motor current).
class IdealPositionJoint final : public systems::LeafSystem {
 public:
  IdealPositionJoint(double bandwidth, double theta0) : LeafSystem("joint"), w_(bandwidth) {
    setpoint_ = DeclareInputPort<double>("setpoint");
    DeclareContinuousState(Eigen::VectorXd::Constant(1, theta0), {"angle"});
    angle_ = DeclareOutputPort<double>(
        "angle", [this](const systems::Context& c, double* y) { *y = continuous_state(c)[0]; },
        systems::Feedthrough::None());
    rate_ = DeclareOutputPort<double>(
        "angular_velocity",
        [this](const systems::Context& c, double* y) {
          *y = w_ * (EvalInput(c, setpoint_) - continuous_state(c)[0]);
        },
        systems::Feedthrough::All());
  }
  void DoCalcTimeDerivatives(const systems::Context& c, std::span<double> d) const override {
    d[0] = w_ * (EvalInput(c, setpoint_) - continuous_state(c)[0]);
  }
  systems::InputPort<double> setpoint_;
  systems::OutputPort<double> angle_, rate_;

 private:
  double w_;
};

std::unique_ptr<systems::Diagram> IdealWorld(const diagrams::RigConfig& rig_config) {
  const WristConfig& config = diagrams::AsWrist(rig_config);
  systems::DiagramBuilder b("world");
  auto* joint = b.AddSystem<IdealPositionJoint>(300.0, config.StartPosition());
  plants::JointHumanLimbParameters p;
  p.c_h = config.loop.human.c_h;
  p.k_h = config.loop.human.k_h;
  p.k1 = config.loop.human.k1;
  p.k2 = config.loop.human.k2;
  auto* hand = b.AddSystem<plants::JointHumanLimb>("human", p);
  const auto intention = diagrams::AddIntentionSource(b, config.Intention());
  b.Connect(intention, hand->get_intention_input());
  b.Connect(joint->angle_, hand->get_angle_input());
  b.Connect(joint->rate_, hand->get_angular_velocity_input());
  b.ExportInput(joint->setpoint_, joint_ports::kDriveSetpoint);
  b.ExportOutput(hand->get_torque_output(), joint_ports::kExternalTorque);
  b.ExportOutput(joint->angle_, joint_ports::kAngle);
  b.ExportOutput(joint->rate_, joint_ports::kAngularVelocity);
  return b.Build();
}

double MaxAbsDifference(const systems::Logger& a, const systems::Logger& b, const char* column) {
  const std::vector<double> x = a.Column(column), y = b.Column(column);
  EXPECT_EQ(x.size(), y.size());
  double worst = 0;
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    worst = std::max(worst, std::abs(x[i] - y[i]));
  return worst;
}

TEST(WristLoopTest, ControllerAndWorldAreSubsystemsClosedByPortName) {
  WristConfig config;
  config.loop.scenario = Scenario::kPeriodic;
  config.loop.law = "learning";
  const diagrams::ClosedLoop loop = kWrist.BuildLoop(config);
  EXPECT_EQ(loop.diagram->name(), "wrist_periodic_learning");
  ASSERT_EQ(loop.diagram->num_subsystems(), 2);
  EXPECT_EQ(loop.controller->name(), "controller");
  EXPECT_EQ(loop.world->name(), "world");
  // The theorems' τ is the hand's true torque, which the simulated world has besides the sensor's.
  EXPECT_TRUE(loop.signals.force.valid());
  EXPECT_NE(loop.signals.force.name(), loop.signals.measured_force.name());
  EXPECT_TRUE(loop.signals.intention.valid());
  EXPECT_TRUE(diagrams::HasOutput(*loop.world, "motor_current"));
  EXPECT_TRUE(loop.signals.estimate.valid());
  systems::Logger log(1e-3);
  kWrist.AddTrajectoryColumns(loop, config, &log);
  EXPECT_EQ(log.column_names(),
            (std::vector<std::string>{"t", "theta", "thetadot", "theta_h", "tau", "x0", "xd",
                                      "theta_r", "setpoint", "current", "xh_hat", "ch_hat",
                                      "k1_hat", "k2_hat", "tau_filtered"}));
  config.loop.sensor.bias = 0.01;
  config.loop.law = "impedance";
  const diagrams::ClosedLoop biased = kWrist.BuildLoop(config);
  EXPECT_FALSE(biased.signals.estimate.valid());
  systems::Logger log2(1e-3);
  kWrist.AddTrajectoryColumns(biased, config, &log2);
  EXPECT_EQ(log2.column_names().back(), "tau_measured");
}

// The same controller against the simulated wrist and against a world written here: the drive
// model tracks within 5e-4 rad, so the hand's torque may differ by at most about k_h times the
// two worlds' tracking errors plus c_h times their rate difference: 0.01 N m is a generous bound.
TEST(WristLoopTest, TheSameControllerRunsAgainstAnotherWorld) {
  WristConfig config;
  config.loop.scenario = Scenario::kArbitrary;
  config.loop.law = "learning";
  const study::RunResult simulated = study::RunLoop(kWrist, config);
  study::LoopRunOptions against_ideal;
  against_ideal.world = IdealWorld;
  const study::RunResult ideal = study::RunLoop(kWrist, config, against_ideal);
  ASSERT_TRUE(simulated.status.ok()) << simulated.status.message;
  ASSERT_TRUE(ideal.status.ok()) << ideal.status.message;
  // Without a true torque the metrics are about the measured one, and the columns say so.
  EXPECT_NO_THROW(ideal.trajectory->ColumnIndex("tau_measured"));
  EXPECT_THROW(ideal.trajectory->ColumnIndex("theta_h"), std::invalid_argument);
  EXPECT_THROW(ideal.trajectory->ColumnIndex("current"), std::invalid_argument);
  EXPECT_LT(MaxAbsDifference(*simulated.trajectory, *ideal.trajectory, "tau"), 0.01);
  EXPECT_NEAR(ideal.force.rms, simulated.force.rms, 0.05 * simulated.force.rms);
  const diagrams::ClosedLoop a = kWrist.BuildLoop(config),
                             b = kWrist.BuildLoopWith(config, IdealWorld(config));
  EXPECT_EQ(typeid(*a.controller), typeid(*b.controller));
  EXPECT_EQ(a.controller->num_subsystems(), b.controller->num_subsystems());
}

TEST(WristLoopTest, AWorldWithTheWrongBoundaryIsRefusedNamingThePort) {
  const WristConfig config;
  auto no_rate = [](const WristConfig& c) {
    systems::DiagramBuilder b("world");
    auto* joint = b.AddSystem<IdealPositionJoint>(300.0, c.StartPosition());
    b.ExportInput(joint->setpoint_, joint_ports::kDriveSetpoint);
    b.ExportOutput(joint->angle_, joint_ports::kAngle);
    b.ExportOutput(joint->angle_, joint_ports::kExternalTorque);
    return b.Build();
  };
  try {
    kWrist.BuildLoopWith(config, no_rate(config));
    FAIL();
  } catch (const systems::DiagramError& e) {
    EXPECT_NE(std::string(e.what()).find("angular_velocity"), std::string::npos) << e.what();
  }
  EXPECT_THROW(kWrist.BuildLoopWith(config, std::unique_ptr<systems::Diagram>()),
               systems::DiagramError);
}

// The drive follows in every mode, so the interaction is the same whichever setpoint the
// controller sends: within k_h times the larger tracking error (≤ 5e-4 rad) ≈ 1e-3 N m.
TEST(WristLoopTest, DriveModesGiveTheSameInteraction) {
  WristConfig config;
  config.loop.law = "impedance";
  const study::RunResult position = study::RunLoop(kWrist, config);
  for (auto mode : {hardware::epos2::Epos2Mode::kVelocity, hardware::epos2::Epos2Mode::kCurrent}) {
    config.drive_mode = mode;
    const study::RunResult r = study::RunLoop(kWrist, config);
    ASSERT_TRUE(r.status.ok()) << r.status.message;
    EXPECT_LT(MaxAbsDifference(*position.trajectory, *r.trajectory, "tau"), 2e-3)
        << hardware::epos2::Epos2ModeKey(mode);
    EXPECT_LT(r.Metric("max_tracking_error"), 1e-3) << hardware::epos2::Epos2ModeKey(mode);
  }
}

// rk4 at 50 µs (the default) against CVODE Adams at rtol 1e-8: the 10 kHz current regulator
// restarts the integrator every 0.1 ms, so both resolve the same piecewise-smooth solution.
TEST(WristLoopTest, DefaultRk4AgreesWithTightCvode) {
  WristConfig config;
  config.loop.law = "adaptive";
  config.loop.duration = 4.0;
  const study::RunResult rk4 = study::RunLoop(kWrist, config);
  config.loop.integrator = systems::IntegratorKind::kCvodeAdams;
  config.loop.settings.rtol = 1e-8;
  config.loop.settings.atol = 1e-10;
  const study::RunResult cvode = study::RunLoop(kWrist, config);
  ASSERT_TRUE(cvode.status.ok()) << cvode.status.message;
  EXPECT_LT(MaxAbsDifference(*rk4.trajectory, *cvode.trajectory, "tau"), 1e-7);
  EXPECT_LT(MaxAbsDifference(*rk4.trajectory, *cvode.trajectory, "theta"), 1e-8);
}

// A torque sensor bias b: the controller drives the measured torque to zero, so the true torque
// settles at −b and the joint at θ_h − b/k_h (impedance control, point to point).
TEST(WristLoopTest, SensorBiasMovesTheRestByBiasOverStiffness) {
  WristConfig config;
  config.loop.law = "impedance";
  config.loop.sensor.bias = 0.02;
  const study::RunResult biased = study::RunLoop(kWrist, config);
  config.loop.sensor.bias = 0.0;
  const study::RunResult clean = study::RunLoop(kWrist, config);
  EXPECT_NEAR(biased.force.final_value, -0.02, 1e-4);
  // dτ/dθ = k_h − k1 (1 − θ²)/(1 + θ²)² ≈ k_h − 0.02 at rest.
  const double theta = clean.final_position;
  const double stiffness = config.loop.human.k_h - config.loop.human.k1 * (1 - theta * theta) /
                                                       std::pow(1 + theta * theta, 2);
  EXPECT_NEAR(biased.final_position - clean.final_position, -0.02 / stiffness, 1e-4);
}

TEST(WristLoopTest, SensorNoiseIsReproducibleFromItsSeed) {
  WristConfig config;
  config.loop.scenario = Scenario::kArbitrary;
  config.loop.law = "impedance";
  config.loop.duration = 2.0;
  config.loop.sensor.noise_stddev = 0.005;
  config.loop.sensor.delay_ticks = 2;
  const study::RunResult a = study::RunLoop(kWrist, config), b = study::RunLoop(kWrist, config);
  EXPECT_EQ(MaxAbsDifference(*a.trajectory, *b.trajectory, "tau_measured"), 0.0);
  config.loop.sensor.seed = 2;
  const study::RunResult c = study::RunLoop(kWrist, config);
  EXPECT_GT(MaxAbsDifference(*a.trajectory, *c.trajectory, "tau_measured"), 1e-3);
  // The delay: the first two samples read 0.
  EXPECT_EQ(a.trajectory->at(0, a.trajectory->ColumnIndex("tau_measured")), 0.0);
}

// Once running, a tick of the whole loop (controller, drive model at 10 kHz, joint, hand) and the
// logging allocate nothing, in every drive mode and with the learning memory.
TEST(WristLoopTest, SteppingAllocatesNothing) {
  for (auto mode : {hardware::epos2::Epos2Mode::kPosition, hardware::epos2::Epos2Mode::kVelocity,
                    hardware::epos2::Epos2Mode::kCurrent}) {
    WristConfig config;
    config.loop.scenario = Scenario::kPeriodic;
    config.loop.law = "learning";
    config.drive_mode = mode;
    config.loop.sensor.noise_stddev = 1e-3;
    config.loop.sensor.delay_ticks = 1;
    const diagrams::ClosedLoop loop = kWrist.BuildLoop(config);
    systems::SimulatorConfig sim_config;
    sim_config.integrator = config.loop.integrator;
    sim_config.settings = config.loop.settings;
    systems::Simulator sim(*loop.diagram, sim_config);
    systems::Logger log(config.loop.log_period);
    kWrist.AddTrajectoryColumns(loop, config, &log);
    sim.AddLogger(&log);
    ASSERT_TRUE(sim.AdvanceTo(0.05).ok());
    log.Reserve(2000);
    // Simulator::AdvanceTo formats its status message ("reached t = … s") when it returns, which
    // allocates once per call past the short-string buffer: count a short and a long advance, and
    // require that stepping 0.1 s or 1 s more costs the same (nothing per step).
    long short_run = 0, long_run = 0;
    systems::SimulationStatus status;
    {
      forcesync::test::AllocationCounter counter;
      status = sim.AdvanceTo(0.15);
      short_run = counter.count();
    }
    ASSERT_TRUE(status.ok()) << status.message;
    {
      forcesync::test::AllocationCounter counter;
      status = sim.AdvanceTo(1.15);
      long_run = counter.count();
    }
    ASSERT_TRUE(status.ok()) << status.message;
    EXPECT_EQ(long_run, short_run) << hardware::epos2::Epos2ModeKey(mode);
    EXPECT_LE(long_run, 1) << hardware::epos2::Epos2ModeKey(mode);
  }
}

}  // namespace
}  // namespace forcesync::rigs
