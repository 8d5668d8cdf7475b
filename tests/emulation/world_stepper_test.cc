#include "emulation/world_stepper.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/zero_order_hold.h"

namespace forcesync::emulation {
namespace {

// u ─▶ ZeroOrderHold (1 kHz) ─▶ y
struct HeldWorld {
  HeldWorld() {
    systems::DiagramBuilder b("world");
    auto* hold = b.AddSystem<primitives::ZeroOrderHold<double>>("hold", 1e-3);
    u = b.ExportInput(hold->get_input(), "u");
    y = b.ExportOutput(hold->get_output(), "y");
    diagram = b.Build();
    auto context = diagram->CreateDefaultContext();
    context->FixInputPort(u, 0.0);
    stepper =
        std::make_unique<WorldStepper>(*diagram, std::move(context), systems::SimulatorConfig{});
  }
  std::unique_ptr<systems::Diagram> diagram;
  systems::InputPort<double> u;
  systems::OutputPort<double> y;
  std::unique_ptr<WorldStepper> stepper;
};

// 10 000 steps of 0.1 ms end on the 1000th tick exactly, not on their rounded sum.
TEST(WorldStepperTest, SummedStepsLandOnTheWorldsTicksExactly) {
  HeldWorld w;
  for (int k = 0; k < 10000; ++k) w.stepper->Advance(1e-4, "Test");
  EXPECT_EQ(w.stepper->context().time(), 1.0);
  EXPECT_TRUE(w.stepper->status().ok());
}

// Step k holds u = k over [k, k + 1) · 0.5 ms. The tick at 1 ms is the end of step 1 and is left
// pending: it samples step 2's input.
TEST(WorldStepperTest, ATickOnAStepsEndReadsTheNextStepsInput) {
  HeldWorld w;
  double y[4] = {};
  for (int k = 0; k < 4; ++k) {
    w.stepper->context().FixInputPort(w.u, static_cast<double>(k));
    w.stepper->Advance(0.5e-3, "Test");
    y[k] = w.stepper->context().GetOutput(w.y);
  }
  EXPECT_EQ(y[1], 0.0);  // at 1 ms: still the sample of t = 0
  EXPECT_EQ(y[2], 2.0);  // the 1 ms tick took step 2's u
  EXPECT_EQ(y[3], 2.0);
}

TEST(WorldStepperTest, ABadStepIsRefusedNamingTheCaller) {
  HeldWorld w;
  try {
    w.stepper->Advance(0.0, "SomePhysics");
    FAIL() << "accepted dt = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SomePhysics::Step: dt = 0"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(WorldStepper::CheckStep(-1e-3, "X"), std::invalid_argument);
}

}  // namespace
}  // namespace forcesync::emulation
