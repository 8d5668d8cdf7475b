// Epos2MotionRegulator with its run-time demand kind (Epos2MotionRegulatorSettings::
// demand_kind_input), as the rig emulator's drive switches its power stage: the law chosen tick by
// tick, the state restarted when the kind changes, power off and current passed at once.

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "plants/epos2_motion_regulator.h"
#include "systems/framework/context.h"
#include "systems/framework/event_executor.h"

namespace forcesync::plants {
namespace {

constexpr double kT = 1e-3;

Epos2MotionRegulatorSettings Gains(bool kind_input, double current_limit = 1e4) {
  Epos2MotionRegulatorSettings s;
  s.mode = hardware::epos2::Epos2Mode::kPosition;
  s.period = kT;
  s.position_kp = 100.0;
  s.position_ki = 2000.0;
  s.position_kd = 2.0;
  s.velocity_kp = 3.0;
  s.velocity_ki = 200.0;
  s.velocity_feedforward = 0.02;
  s.acceleration_feedforward = 0.01;
  s.current_limit = current_limit;
  s.demand_kind_input = kind_input;
  return s;
}

struct Tick {
  Epos2DemandKind kind;
  double setpoint, angle, rate;
};

// Ticks the regulator alone; returns i_d after each tick.
std::vector<double> Demands(const Epos2MotionRegulator& reg, const std::vector<Tick>& ticks) {
  auto context = reg.CreateDefaultContext();
  systems::EventExecutor executor(context.get());
  std::vector<double> out;
  for (size_t j = 0; j < ticks.size(); ++j) {
    context->FixInputPort(reg.get_demand_kind_input(), ticks[j].kind);
    context->FixInputPort(reg.get_setpoint_input(), ticks[j].setpoint);
    context->FixInputPort(reg.get_angle_input(), ticks[j].angle);
    context->FixInputPort(reg.get_angular_velocity_input(), ticks[j].rate);
    EXPECT_TRUE(executor.Tick(static_cast<double>(j) * kT).ok);
    out.push_back(context->GetOutput(reg.get_current_demand_output()));
  }
  return out;
}

TEST(Epos2MotionRegulatorDemandKindTest, WithoutTheOptionTheBlockIsUnchanged) {
  const Epos2MotionRegulator reg("drive", Gains(false));
  EXPECT_EQ(reg.num_input_ports(), 3);
  EXPECT_FALSE(reg.get_demand_kind_input().valid());
  auto context = reg.CreateDefaultContext();
  EXPECT_EQ(context->discrete_state().size(), 5);
}

TEST(Epos2MotionRegulatorDemandKindTest, TheKindChoosesTheLawAndAChangeRestartsTheState) {
  const Epos2MotionRegulator reg("drive", Gains(true));
  ASSERT_EQ(reg.num_input_ports(), 4);
  EXPECT_EQ(reg.get_demand_kind_input().name(), "demand_kind");
  using K = Epos2DemandKind;
  const std::vector<double> i_d = Demands(reg, {{K::kPosition, 0.10, 0.09, 0.0},
                                                {K::kPosition, 0.10, 0.095, 0.0},
                                                {K::kVelocity, 0.50, 7.0, 0.2},
                                                {K::kVelocity, 0.50, 7.0, 0.4},
                                                {K::kPowerOff, 0.50, 7.0, 0.4},
                                                {K::kPosition, 0.20, 0.18, 0.0}});
  // Position from a fresh state: P only at the first tick, then P + I + D (setpoint constant).
  EXPECT_NEAR(i_d[0], 100 * 0.01, 1e-12);
  EXPECT_NEAR(i_d[1], 100 * 0.005 + 2000 * kT * 0.01 + 2.0 * (0.005 - 0.01) / kT, 1e-10);
  // Velocity restarts: no integral of the position error, no feed-forward of a setpoint jump.
  EXPECT_NEAR(i_d[2], 3.0 * 0.3 + 0.02 * 0.5, 1e-12);
  EXPECT_NEAR(i_d[3], 3.0 * 0.1 + 200 * kT * 0.3 + 0.02 * 0.5, 1e-12);
  EXPECT_EQ(i_d[4], 0.0);  // power off
  // Back to position: the history (velocity's integral, the old setpoints) is gone.
  EXPECT_NEAR(i_d[5], 100 * 0.02, 1e-12);
}

TEST(Epos2MotionRegulatorDemandKindTest, CurrentAndPowerOffActAtOnceBetweenTicks) {
  const Epos2MotionRegulator reg("drive", Gains(true, 5.0));
  auto context = reg.CreateDefaultContext();
  systems::EventExecutor executor(context.get());
  context->FixInputPort(reg.get_demand_kind_input(), Epos2DemandKind::kPosition);
  context->FixInputPort(reg.get_setpoint_input(), 0.05);
  context->FixInputPort(reg.get_angle_input(), 0.0);
  context->FixInputPort(reg.get_angular_velocity_input(), 0.0);
  ASSERT_TRUE(executor.Tick(0.0).ok);
  EXPECT_NEAR(context->GetOutput(reg.get_current_demand_output()), 5.0, 1e-12);  // 100·0.05
  // Between ticks: current mode hands the setpoint straight through, clamped to ±i_max.
  context->FixInputPort(reg.get_demand_kind_input(), Epos2DemandKind::kCurrent);
  context->FixInputPort(reg.get_setpoint_input(), -1.25);
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(reg.get_current_demand_output()), -1.25);
  context->FixInputPort(reg.get_setpoint_input(), 9.0);
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(reg.get_current_demand_output()), 5.0);
  // Power off: nothing, from the instant it is asked.
  context->FixInputPort(reg.get_demand_kind_input(), Epos2DemandKind::kPowerOff);
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(reg.get_current_demand_output()), 0.0);
  // Position again between ticks: the last tick's held value until the next tick computes anew.
  context->FixInputPort(reg.get_demand_kind_input(), Epos2DemandKind::kPosition);
  context->EvalOutputs();
  EXPECT_NEAR(context->GetOutput(reg.get_current_demand_output()), 5.0, 1e-12);
}

TEST(Epos2MotionRegulatorDemandKindTest, TheKindIsPartOfTheDynamicState) {
  const Epos2MotionRegulator reg("drive", Gains(true));
  auto context = reg.CreateDefaultContext();
  ASSERT_EQ(context->discrete_state().size(), 6);
  EXPECT_EQ(context->discrete_state()[5], -1.0);  // no tick yet
  systems::EventExecutor executor(context.get());
  context->FixInputPort(reg.get_demand_kind_input(), Epos2DemandKind::kVelocity);
  context->FixInputPort(reg.get_setpoint_input(), 0.0);
  context->FixInputPort(reg.get_angle_input(), 0.0);
  context->FixInputPort(reg.get_angular_velocity_input(), 0.0);
  ASSERT_TRUE(executor.Tick(0.0).ok);
  EXPECT_EQ(context->discrete_state()[5], 2.0);
  const std::vector<std::string> names = context->DynamicStateNames();
  EXPECT_EQ(names.back(), "drive.demand_kind");
}

}  // namespace
}  // namespace forcesync::plants
