#include "systems/framework/context.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "systems/framework/diagram_builder.h"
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
