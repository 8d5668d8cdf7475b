#include "systems/framework/parameter_tuner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/event_executor.h"
#include "systems/framework/framework_error.h"
#include "systems/framework/leaf_system.h"
#include "tests/support/counting_allocator.h"

namespace forcesync::systems {
namespace {

/// A discrete block with two parameters: "gain" (at once, counted by the hook) and "ramped"
/// (ramped over 10 ms); its update writes the values it sees into its state.
class Tunable final : public LeafSystem {
 public:
  explicit Tunable(std::string name) : LeafSystem(std::move(name)) {
    gain_ = DeclareNumericParameter("gain", 1.0, 0.0, 10.0, "N/m");
    ramped_ = DeclareNumericParameter("ramped", 2.0, -100.0, 100.0, "m");
    DeclareParameterRamp(ramped_, 0.01);
    DeclareDiscreteState(Eigen::Vector2d::Zero(), {"seen_gain", "seen_ramped"});
    DeclarePeriodicDiscreteUpdate(1e-3, 0.0, &Tunable::Update);
    y_ = DeclareOutputPort<double>("y", &Tunable::CalcY, Feedthrough::None());
  }
  void OnParameterChanged(Context&, int index, double old_value) const override {
    ++hook_calls;
    last_index = index;
    last_old = old_value;
  }
  mutable int hook_calls = 0;
  mutable int last_index = -1;
  mutable double last_old = 0.0;

 private:
  void Update(const Context& c, std::span<double> x) const {
    x[0] = parameter(c, gain_);
    x[1] = parameter(c, ramped_);
  }
  void CalcY(const Context& c, double* y) const { *y = parameter(c, gain_); }
  int gain_, ramped_;
  OutputPort<double> y_;
};

class ParameterTunerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    DiagramBuilder b("root");
    block_ = b.AddSystem<Tunable>("block");
    diagram_ = b.Build();
    context_ = diagram_->CreateDefaultContext();
    tuner_ = std::make_unique<ParameterTuner>(context_.get(), 1e-3);
  }
  double gain() const { return context_->GetParameter(*block_, "gain"); }
  double ramped() const { return context_->GetParameter(*block_, "ramped"); }
  Tunable* block_;
  std::unique_ptr<Diagram> diagram_;
  std::unique_ptr<Context> context_;
  std::unique_ptr<ParameterTuner> tuner_;
};

TEST_F(ParameterTunerTest, ListsParametersWithUnitsRangesAndRamps) {
  ASSERT_EQ(tuner_->parameters().size(), 2u);
  EXPECT_EQ(tuner_->parameters()[0].name, "block.gain");
  EXPECT_EQ(tuner_->parameters()[0].unit, "N/m");
  EXPECT_EQ(tuner_->parameters()[0].upper, 10.0);
  EXPECT_EQ(tuner_->parameters()[0].ramp_time, 0.0);
  EXPECT_EQ(tuner_->parameters()[1].ramp_time, 0.01);
  EXPECT_EQ(tuner_->IndexOf("block.ramped"), 1);
  EXPECT_EQ(tuner_->IndexOf("block.nope"), -1);
}

TEST_F(ParameterTunerTest, ARequestAppliesAtTheNextTickAndIsRecorded) {
  EXPECT_FALSE(tuner_->ApplyDue(0.0));
  const ParameterRequestResult r = tuner_->Request("block.gain", 3.0);
  ASSERT_TRUE(r.accepted) << r.reason;
  EXPECT_EQ(gain(), 1.0);  // nothing until the tick
  EXPECT_LT(tuner_->applied_ticket(), r.ticket);
  EXPECT_TRUE(tuner_->ApplyDue(0.002));
  EXPECT_EQ(gain(), 3.0);
  EXPECT_EQ(tuner_->Value(0), 3.0);
  EXPECT_EQ(tuner_->applied_ticket(), r.ticket);
  EXPECT_EQ(block_->hook_calls, 1);
  EXPECT_EQ(block_->last_index, 0);
  EXPECT_EQ(block_->last_old, 1.0);
  const auto changes = tuner_->changes();
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].time, 0.002);
  EXPECT_EQ(changes[0].name, "block.gain");
  EXPECT_EQ(changes[0].old_value, 1.0);
  EXPECT_EQ(changes[0].new_value, 3.0);
  EXPECT_FALSE(tuner_->ApplyDue(0.003));  // nothing more to do
  tuner_->ClearChanges();
  EXPECT_TRUE(tuner_->changes().empty());
}

TEST_F(ParameterTunerTest, RefusesWithTheReasonAndChangesNothing) {
  auto refused = [&](const char* name, double v, const char* why) {
    const ParameterRequestResult r = tuner_->Request(name, v);
    EXPECT_FALSE(r.accepted) << name << " = " << v;
    EXPECT_NE(r.reason.find(why), std::string::npos) << r.reason;
  };
  refused("block.gain", 11.0, "out of range; allowed [0, 10] N/m");
  refused("block.gain", -1.0, "out of range");
  refused("block.gain", std::nan(""), "out of range");
  refused("block.nope", 1.0, "no parameter 'block.nope'");
  tuner_->SetReadOnly("block.gain", "a safety limit");
  refused("block.gain", 2.0, "read-only: a safety limit");
  EXPECT_FALSE(tuner_->IsSettable(0));
  EXPECT_TRUE(tuner_->IsSettable(1));
  tuner_->DisableSetting("hardware run without --live-tune");
  refused("block.ramped", 2.0, "--live-tune");
  EXPECT_FALSE(tuner_->ApplyDue(0.0));
  EXPECT_EQ(gain(), 1.0);
  EXPECT_TRUE(tuner_->changes().empty());
  EXPECT_THROW(tuner_->SetReadOnly("block.nope", ""), ParameterError);
  EXPECT_THROW(tuner_->Schedule(0.5, "block.gain", 1.0), ParameterError);
}

TEST_F(ParameterTunerTest, AReadOnlyPrefixMarksEveryParameterUnderIt) {
  EXPECT_EQ(tuner_->SetReadOnlyPrefix("block.", "the world"), 2);
  EXPECT_FALSE(tuner_->Request("block.ramped", 1.0).accepted);
}

TEST_F(ParameterTunerTest, ARampedParameterMovesLinearlyOverItsRampTime) {
  ASSERT_TRUE(tuner_->Request("block.ramped", 12.0).accepted);
  std::vector<double> seen;
  for (int k = 0; k < 12; ++k) {
    tuner_->ApplyDue(k * 1e-3);
    seen.push_back(ramped());
  }
  // 10 ms at 1 ms ticks: 10 steps of 1, the first at the tick of the change.
  for (int k = 0; k < 10; ++k) EXPECT_DOUBLE_EQ(seen[k], 2.0 + (k + 1)) << k;
  EXPECT_EQ(seen[9], 12.0);
  EXPECT_EQ(seen[11], 12.0);
  EXPECT_FALSE(tuner_->ramping());
  EXPECT_EQ(block_->hook_calls, 10);        // after every step
  ASSERT_EQ(tuner_->changes().size(), 1u);  // one change, recorded at its start
  EXPECT_EQ(tuner_->changes()[0].new_value, 12.0);
}

TEST_F(ParameterTunerTest, ANewChangeDuringARampStartsFromWhereItIs) {
  ASSERT_TRUE(tuner_->Request("block.ramped", 12.0).accepted);
  for (int k = 0; k < 5; ++k) tuner_->ApplyDue(k * 1e-3);
  EXPECT_DOUBLE_EQ(ramped(), 7.0);
  ASSERT_TRUE(tuner_->Request("block.ramped", -3.0).accepted);
  tuner_->ApplyDue(5e-3);
  EXPECT_DOUBLE_EQ(ramped(), 6.0);
  const auto changes = tuner_->changes();
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_DOUBLE_EQ(changes[1].old_value, 7.0);
}

TEST_F(ParameterTunerTest, ScheduledChangesApplyAtTheFirstTickAtOrAfterTheirTime) {
  tuner_->Schedule(0.0025, "block.gain", 4.0);
  tuner_->Schedule(0.001, "block.gain", 2.0);
  tuner_->ApplyDue(0.0);
  EXPECT_EQ(gain(), 1.0);
  tuner_->ApplyDue(0.001);
  EXPECT_EQ(gain(), 2.0);
  tuner_->ApplyDue(0.002);
  EXPECT_EQ(gain(), 2.0);
  tuner_->ApplyDue(0.003);
  EXPECT_EQ(gain(), 4.0);
  const auto changes = tuner_->changes();
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].time, 0.001);
  EXPECT_EQ(changes[1].time, 0.003);
  EXPECT_THROW(tuner_->Schedule(0.1, "block.gain", 20.0), ParameterError);
  EXPECT_THROW(tuner_->Schedule(INFINITY, "block.gain", 2.0), ParameterError);
}

TEST_F(ParameterTunerTest, SchedulesFromTheTextOfSetAt) {
  tuner_->ScheduleText("0.002:block.gain=7.5");
  for (int k = 0; k <= 2; ++k) tuner_->ApplyDue(k * 1e-3);
  EXPECT_EQ(gain(), 7.5);
  for (const char* bad : {"", "0.1", "0.1:block.gain", "x:block.gain=1", "0.1:block.gain=y",
                          "0.1:=1", "0.1:block.gain=1e"}) {
    try {
      tuner_->ScheduleText(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find("expected T:NAME=VALUE"), std::string::npos) << e.what();
    }
  }
  try {
    tuner_->ScheduleText("0.1:block.gain=20");
    ADD_FAILURE() << "out of range accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("out of range; allowed [0, 10]"), std::string::npos)
        << e.what();
  }
}

TEST_F(ParameterTunerTest, AFullRequestRingRefusesUntilTheNextTick) {
  for (int i = 0; i < ParameterTuner::kRequestCapacity; ++i)
    ASSERT_TRUE(tuner_->Request("block.gain", 1.0 + i % 5).accepted) << i;
  const ParameterRequestResult full = tuner_->Request("block.gain", 2.0);
  EXPECT_FALSE(full.accepted);
  EXPECT_NE(full.reason.find("waiting for the next tick"), std::string::npos) << full.reason;
  tuner_->ApplyDue(0.0);
  EXPECT_TRUE(tuner_->Request("block.gain", 2.0).accepted);
}

// Requests from several threads while a tick thread applies them: every accepted request is
// applied exactly once, in its thread's order.
TEST_F(ParameterTunerTest, ConcurrentRequestsAreEachAppliedOnce) {
  std::atomic<bool> stop{false};
  std::thread tick([&] {
    for (long k = 0; !stop.load(); ++k) tuner_->ApplyDue(k * 1e-3);
  });
  std::atomic<int> accepted{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 3; ++c)
    clients.emplace_back([&, c] {
      for (int i = 0; i < 300; ++i)
        if (tuner_->Request("block.gain", c + 1.0).accepted) accepted.fetch_add(1);
    });
  for (auto& t : clients) t.join();
  while (tuner_->applied_ticket() < accepted.load()) std::this_thread::yield();
  stop.store(true);
  tick.join();
  EXPECT_EQ(static_cast<int>(tuner_->changes().size()), accepted.load());
}

// The EventExecutor applies a change before the tick's updates: the update of the tick of the
// change already sees it.
TEST_F(ParameterTunerTest, TheExecutorAppliesChangesBeforeTheTicksUpdates) {
  EventExecutor executor(context_.get());
  executor.SetParameterTuner(tuner_.get());
  EXPECT_EQ(executor.parameter_tuner(), tuner_.get());
  tuner_->Schedule(0.002, "block.gain", 5.0);
  for (int k = 0; k <= 2; ++k) ASSERT_TRUE(executor.Tick(k * 1e-3).ok);
  EXPECT_EQ(context_->GetDiscreteState(*block_)[0], 5.0);  // seen by the update at 0.002
  EXPECT_EQ(context_->GetOutput(block_->GetOutputPort<double>("y")), 5.0);
}

}  // namespace
}  // namespace forcesync::systems

namespace forcesync::systems {
namespace {

// The tick's side allocates nothing: requests, their application, ramps (the records are
// reserved up front).
TEST_F(ParameterTunerTest, ApplyingChangesAllocatesNothing) {
  long allocations = -1;
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 50; ++k) {
      if (k % 10 == 0) {
        tuner_->Request("block.gain", 1.0 + k / 10);
        tuner_->Request("block.ramped", -5.0 + k);
      }
      tuner_->ApplyDue(k * 1e-3);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << "heap allocations while applying changes";
  EXPECT_EQ(tuner_->changes().size(), 10u);
}

}  // namespace
}  // namespace forcesync::systems
