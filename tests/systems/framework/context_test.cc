#include "systems/framework/context.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>

#include "systems/framework/diagram_builder.h"
#include "tests/support/counting_allocator.h"
#include "tests/systems/framework/test_blocks.h"

namespace forcesync::systems {
namespace {

using ::testing::HasSubstr;

/// One continuous state of size 2, a discrete state of size 3, a parameter "gain" in [0, 10].
class Stateful final : public LeafSystem {
 public:
  explicit Stateful(std::string name) : LeafSystem(std::move(name)) {
    DeclareContinuousState(Eigen::Vector2d(1, 2), {"a", "b"});
    DeclareDiscreteState(Eigen::Vector3d(3, 4, 5));
    gain_ = DeclareNumericParameter("gain", 2.0, 0.0, 10.0);
    y_ = DeclareOutputPort<double>(
        "y",
        [this](const Context& c, double* y) {
          *y = parameter(c, gain_) * (continuous_state(c)[0] + discrete_state(c)[2]);
        },
        Feedthrough::None());
  }
  void DoCalcTimeDerivatives(const Context&, std::span<double> d) const override {
    d[0] = d[1] = 0.0;
  }
  OutputPort<double> y_;
  int gain_;
};

struct Fixture {
  Fixture() {
    DiagramBuilder b("d");
    first = b.AddSystem<Stateful>("first");
    second = b.AddSystem<Stateful>("second");
    diagram = b.Build();
    context = diagram->CreateDefaultContext();
  }
  Stateful* first;
  Stateful* second;
  std::unique_ptr<Diagram> diagram;
  std::unique_ptr<Context> context;
};

TEST(ContextTest, DefaultsAreLaidOutInContiguousSlices) {
  Fixture f;
  EXPECT_EQ(f.context->continuous_state(), (Eigen::Vector4d() << 1, 2, 1, 2).finished());
  EXPECT_EQ(f.context->discrete_state().size(), 6);
  EXPECT_EQ(f.context->GetContinuousState(*f.second), Eigen::Vector2d(1, 2));
  EXPECT_DOUBLE_EQ(f.context->GetOutput(f.first->y_), 2.0 * (1 + 5));
}

TEST(ContextTest, SettersChangeOnlyTheirBlock) {
  Fixture f;
  f.context->SetContinuousState(*f.second, Eigen::Vector2d(7, 8));
  f.context->SetDiscreteState(*f.first, Eigen::Vector3d(0, 0, 1));
  f.context->SetParameter(*f.second, "gain", 3.0);
  f.context->EvalOutputs();
  EXPECT_DOUBLE_EQ(f.context->GetOutput(f.first->y_), 2.0 * (1 + 1));
  EXPECT_DOUBLE_EQ(f.context->GetOutput(f.second->y_), 3.0 * (7 + 5));
  EXPECT_DOUBLE_EQ(f.context->GetParameter(*f.second, "gain"), 3.0);
}

TEST(ContextTest, WrongSizeIsRefusedNamingTheBlock) {
  Fixture f;
  try {
    f.context->SetContinuousState(*f.first, Eigen::Vector3d(1, 2, 3));
    FAIL();
  } catch (const DiagramError& e) {
    EXPECT_THAT(e.what(), HasSubstr("first"));
    EXPECT_THAT(e.what(), HasSubstr("size 3"));
    EXPECT_THAT(e.what(), HasSubstr("size 2"));
  }
  EXPECT_THROW(f.context->SetDiscreteState(*f.first, Eigen::Vector2d(1, 2)), DiagramError);
}

TEST(ContextTest, ParameterOutOfRangeIsRefusedWithNameValueAndRange) {
  Fixture f;
  try {
    f.context->SetParameter(*f.first, "gain", 12.5);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_THAT(e.what(), HasSubstr("first"));
    EXPECT_THAT(e.what(), HasSubstr("gain"));
    EXPECT_THAT(e.what(), HasSubstr("12.5"));
    EXPECT_THAT(e.what(), HasSubstr("[0, 10]"));
  }
  EXPECT_DOUBLE_EQ(f.context->GetParameter(*f.first, "gain"), 2.0);  // unchanged
  try {
    f.context->SetParameter(*f.first, "gian", 1.0);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_THAT(e.what(), HasSubstr("gian"));
    EXPECT_THAT(e.what(), HasSubstr("gain"));  // lists the known ones
  }
}

TEST(ContextTest, ForeignBlockIsRefused) {
  Fixture f;
  Fixture g;
  EXPECT_THROW(f.context->SetContinuousState(*g.first, Eigen::Vector2d(1, 2)), DiagramError);
}

TEST(ContextTest, FixInputPortOnlyForRootInputsAndRightSize) {
  DiagramBuilder b("d");
  auto* p = b.AddSystem<test::Pass>("p");
  auto u = b.ExportInput(p->u_, "u");
  auto d = b.Build();
  auto context = d->CreateDefaultContext();
  EXPECT_THROW(context->FixInputPort(p->u_, Eigen::VectorXd::Zero(2)), DiagramError);
  EXPECT_THROW(context->FixInputPort(u, Eigen::VectorXd::Zero(3)), DiagramError);
  EXPECT_NO_THROW(context->FixInputPort(u, Eigen::VectorXd::Zero(2)));
}

TEST(ContextTest, LeafSystemCanBeItsOwnRoot) {
  Stateful alone("alone");
  auto context = alone.CreateDefaultContext();
  EXPECT_DOUBLE_EQ(context->GetOutput(alone.y_), 12.0);
}

}  // namespace
}  // namespace forcesync::systems

namespace forcesync::systems {
namespace {

using ::testing::ElementsAre;

/// A block with state, cache and a parameter, to see what Clone/SetFrom carry.
class Cached final : public LeafSystem {
 public:
  explicit Cached(std::string name) : LeafSystem(std::move(name)) {
    DeclareDiscreteState(Eigen::Vector2d(1, 2), {"a", "b"});
    DeclareCache(Eigen::Vector3d(7, 8, 9));
    k_ = DeclareNumericParameter("k", 1.0, -5.0, 5.0);
    y_ = DeclareOutputPort<double>("y", &Cached::CalcY, Feedthrough::None().TimeInvariant());
  }
  void CalcY(const Context& c, double* y) const { *y = cache(c)[0] + discrete_state(c)[1]; }
  void Poke(const Context& c) const { mutable_cache(c)[0] = 100.0; }
  OutputPort<double> y_;
  int k_;
};

TEST(ContextSnapshotTest, CloneCopiesTimePhaseStateParametersCacheAndOutputs) {
  DiagramBuilder b("d");
  auto* s = b.AddSystem<Stateful>("s");
  auto* c = b.AddSystem<Cached>("c");
  auto d = b.Build();
  auto context = d->CreateDefaultContext();
  context->SetTime(1.5);
  context->MarkEventsDone(1.5);
  context->SetContinuousState(*s, Eigen::Vector2d(3, 4));
  context->SetParameter(*c, "k", -2.0);
  c->Poke(*context);
  context->EvalOutputs();
  auto copy = context->Clone();
  EXPECT_EQ(copy->time(), 1.5);
  EXPECT_TRUE(copy->EventsDoneAt(1.5));
  EXPECT_EQ(copy->GetContinuousState(*s), Eigen::Vector2d(3, 4));
  EXPECT_EQ(copy->GetParameter(*c, "k"), -2.0);
  EXPECT_EQ(copy->cache(), context->cache());
  EXPECT_EQ(copy->GetOutput(c->y_), 102.0);
  // Independent: changing the copy leaves the original alone.
  copy->SetContinuousState(*s, Eigen::Vector2d(0, 0));
  EXPECT_EQ(context->GetContinuousState(*s), Eigen::Vector2d(3, 4));
  // SetFrom restores, and refuses a context of another diagram.
  copy->SetFrom(*context);
  EXPECT_EQ(copy->GetContinuousState(*s), Eigen::Vector2d(3, 4));
  Fixture other;
  EXPECT_THROW(copy->SetFrom(*other.context), DiagramError);
}

// Blocks key caches of values of the continuous state on the serial (TwoLinkArmPlant's sin/cos):
// every way of writing the continuous state must change it, reading must not, and a copy carries
// it with the cache it describes.
TEST(ContextTest, ContinuousStateSerialChangesWithEveryWriteOfTheContinuousState) {
  Fixture f;
  Context& c = *f.context;
  double last = c.continuous_state_serial();
  const auto changed = [&] {
    const double now = c.continuous_state_serial();
    const bool different = now != last;
    last = now;
    return different;
  };
  c.mutable_continuous_state()[0] = 9.0;
  EXPECT_TRUE(changed());
  c.SetContinuousState(*f.first, Eigen::Vector2d(1, 1));
  EXPECT_TRUE(changed());
  c.SetDynamicState(c.GetDynamicState());
  EXPECT_TRUE(changed());
  // Reading, evaluating, time, discrete state and parameters leave it.
  (void)c.continuous_state();
  c.EvalOutputs();
  c.SetTime(0.5);
  c.SetDiscreteState(*f.first, Eigen::Vector3d(0, 0, 0));
  c.SetParameter(*f.first, "gain", 3.0);
  EXPECT_FALSE(changed());
  const std::unique_ptr<Context> copy = c.Clone();
  EXPECT_EQ(copy->continuous_state_serial(), c.continuous_state_serial());
  copy->mutable_continuous_state()[1] = 4.0;
  EXPECT_NE(copy->continuous_state_serial(), c.continuous_state_serial());
  copy->SetFrom(c);
  EXPECT_EQ(copy->continuous_state_serial(), c.continuous_state_serial());
}

TEST(ContextSnapshotTest, DynamicStateIsOneNamedVectorOfContinuousThenDiscreteState) {
  DiagramBuilder b("d");
  auto* s = b.AddSystem<Stateful>("s");
  b.AddSystem<Cached>("c");
  auto d = b.Build();
  auto context = d->CreateDefaultContext();
  EXPECT_EQ(context->num_dynamic_states(), 2 + 3 + 2);
  EXPECT_THAT(context->DynamicStateNames(),
              ElementsAre("s.a", "s.b", "s.xd[0]", "s.xd[1]", "s.xd[2]", "c.a", "c.b"));
  Eigen::VectorXd x = context->GetDynamicState();
  EXPECT_EQ(x, (Eigen::VectorXd(7) << 1, 2, 3, 4, 5, 1, 2).finished());
  x[0] = 10;
  x[6] = -1;
  context->SetDynamicState(x);
  EXPECT_EQ(context->GetContinuousState(*s)[0], 10);
  EXPECT_EQ(context->discrete_state()[4], -1);
  const Eigen::VectorXd cache_before = context->cache();
  EXPECT_EQ(context->cache(), cache_before);  // the cache is not state
  EXPECT_THROW(context->SetDynamicState(Eigen::VectorXd::Zero(6)), DiagramError);
}

TEST(ContextSnapshotTest, ParametersAsOneVectorWithNamesAndRanges) {
  Fixture f;
  const std::vector<ParameterInfo> info = f.context->ParameterInfos();
  ASSERT_EQ(info.size(), 2u);
  EXPECT_EQ(info[0].name, "first.gain");
  EXPECT_EQ(info[1].name, "second.gain");
  EXPECT_EQ(info[1].lower, 0.0);
  EXPECT_EQ(info[1].upper, 10.0);
  f.context->SetParameterVector(Eigen::Vector2d(3, 4));
  EXPECT_EQ(f.context->GetParameter(*f.second, "gain"), 4.0);
  try {
    f.context->SetParameterVector(Eigen::Vector2d(5, 11));
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_THAT(e.what(), HasSubstr("second"));
    EXPECT_THAT(e.what(), HasSubstr("11"));
  }
  EXPECT_EQ(f.context->GetParameter(*f.first, "gain"), 3.0);  // nothing changed
  EXPECT_THROW(f.context->SetParameterVector(Eigen::Vector3d(1, 1, 1)), ParameterError);
}

TEST(ContextSnapshotTest, SetFromAllocatesNothing) {
  Fixture f;
  auto copy = f.context->Clone();
  Eigen::VectorXd x(f.context->num_dynamic_states());
  forcesync::test::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) {
    copy->SetFrom(*f.context);
    f.context->GetDynamicState(std::span<double>(x.data(), x.size()));
    copy->SetDynamicState(std::span<const double>(x.data(), x.size()));
  }
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace forcesync::systems
