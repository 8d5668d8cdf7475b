#include "systems/framework/diagram_builder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "systems/framework/context.h"
#include "tests/systems/framework/test_blocks.h"

namespace forcesync::systems {
namespace {

using test::Pass;
using test::Source2;
using ::testing::HasSubstr;

// Connecting ports of different value types does not compile (checked here at compile time).
template <class O, class I>
concept Connectable = requires(DiagramBuilder& b, const O& out, const I& in) {
  b.Connect(out, in);
};
static_assert(Connectable<OutputPort<double>, InputPort<double>>);
static_assert(Connectable<OutputPort<Eigen::Vector2d>, InputPort<Eigen::Vector2d>>);
static_assert(!Connectable<OutputPort<double>, InputPort<Eigen::Vector2d>>);
static_assert(!Connectable<OutputPort<Eigen::Vector2d>, InputPort<Eigen::Vector3d>>);
static_assert(!Connectable<InputPort<double>, OutputPort<double>>);  // direction matters too

template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const DiagramError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DiagramBuilderTest, ChainEvaluatesInOrderRegardlessOfInsertion) {
  DiagramBuilder b("chain");
  auto* c = b.AddSystem<Pass>("c");
  auto* a = b.AddSystem<Pass>("a");
  auto* bb = b.AddSystem<Pass>("b");
  b.Connect(a->y_, bb->u_);
  b.Connect(bb->y_, c->u_);
  auto u = b.ExportInput(a->u_, "u");
  auto y = b.ExportOutput(c->y_, "y");
  auto diagram = b.Build();
  auto context = diagram->CreateDefaultContext();
  context->FixInputPort(u, Eigen::VectorXd::Constant(2, 1.5));
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(y), Eigen::VectorXd::Constant(2, 12.0));
}

TEST(DiagramBuilderTest, UnconnectedInputIsNamed) {
  DiagramBuilder b("loop");
  b.AddSystem<Pass>("lonely");
  EXPECT_THAT(ErrorOf([&] { b.Build(); }), HasSubstr("lonely.u"));
}

TEST(DiagramBuilderTest, DuplicateSubsystemNameIsRefused) {
  DiagramBuilder b("d");
  b.AddSystem<Pass>("twin");
  EXPECT_THAT(ErrorOf([&] { b.AddSystem<Pass>("twin"); }),
              AllOf(HasSubstr("twin"), HasSubstr("unique")));
}

TEST(DiagramBuilderTest, DuplicateExportNameIsRefused) {
  DiagramBuilder b("d");
  auto* p = b.AddSystem<Pass>("p");
  auto* q = b.AddSystem<Pass>("q");
  b.ExportInput(p->u_, "u");
  EXPECT_THAT(ErrorOf([&] { b.ExportInput(q->u_, "u"); }), HasSubstr("'u'"));
}

TEST(DiagramBuilderTest, AlgebraicLoopIsListedAsBlockPortNames) {
  DiagramBuilder b("d");
  auto* p = b.AddSystem<Pass>("p");
  auto* q = b.AddSystem<Pass>("q");
  b.Connect(p->y_, q->u_);
  b.Connect(q->y_, p->u_);
  const std::string e = ErrorOf([&] { b.Build(); });
  EXPECT_THAT(e, HasSubstr("algebraic loop"));
  EXPECT_THAT(e, HasSubstr("q.u"));
  EXPECT_THAT(e, HasSubstr("p.u"));
  EXPECT_THAT(e, HasSubstr("q.y"));
  EXPECT_THAT(e, HasSubstr("p.y"));
}

TEST(DiagramBuilderTest, LoopThroughStateIsNotAlgebraic) {
  DiagramBuilder b("d");
  auto* p = b.AddSystem<Pass>("p", /*feedthrough=*/false);
  auto* q = b.AddSystem<Pass>("q");
  b.Connect(p->y_, q->u_);
  b.Connect(q->y_, p->u_);
  EXPECT_NO_THROW(b.Build());
}

TEST(DiagramBuilderTest, SizeMismatchNamesBothPorts) {
  DiagramBuilder b("d");
  auto* p = b.AddSystem<Pass>("p", true, 2);
  auto* q = b.AddSystem<Pass>("q", true, 3);
  const std::string e = ErrorOf([&] { b.Connect(p->y_, q->u_); });
  EXPECT_THAT(e, HasSubstr("size mismatch"));
  EXPECT_THAT(e, HasSubstr("p.y"));
  EXPECT_THAT(e, HasSubstr("q.u"));
}

TEST(DiagramBuilderTest, InputConnectedTwiceIsRefused) {
  DiagramBuilder b("d");
  auto* s = b.AddSystem<Source2>("s", Eigen::Vector2d(1, 2));
  auto* t = b.AddSystem<Source2>("t", Eigen::Vector2d(1, 2));
  auto* p = b.AddSystem<Pass>("p");
  (void)s;
  (void)t;
  auto* q = b.AddSystem<Pass>("q");
  b.Connect(q->y_, p->u_);
  EXPECT_THAT(ErrorOf([&] { b.Connect(q->y_, p->u_); }), HasSubstr("already connected"));
}

TEST(DiagramBuilderTest, PortOfForeignSystemIsRefused) {
  DiagramBuilder b1("one");
  DiagramBuilder b2("two");
  auto* p = b1.AddSystem<Pass>("p");
  auto* q = b2.AddSystem<Pass>("q");
  EXPECT_THAT(ErrorOf([&] { b2.Connect(p->y_, q->u_); }), HasSubstr("not added"));
}

TEST(DiagramBuilderTest, NestedDiagramsFlattenAndKeepNames) {
  DiagramBuilder inner_b("inner");
  auto* a = inner_b.AddSystem<Pass>("a");
  auto in = inner_b.ExportInput(a->u_, "in");
  auto out = inner_b.ExportOutput(a->y_, "out");
  auto inner = inner_b.Build();

  DiagramBuilder outer_b("outer");
  auto* first = outer_b.AddSystem(std::move(inner));
  auto* tail = outer_b.AddSystem<Pass>("tail");
  outer_b.Connect(out, tail->u_);
  auto u = outer_b.ExportInput(in, "u");
  auto y = outer_b.ExportOutput(tail->y_, "y");
  auto outer = outer_b.Build();
  EXPECT_EQ(a->path(), "inner/a");
  EXPECT_EQ(first->path(), "inner");
  auto context = outer->CreateDefaultContext();
  context->FixInputPort(u, Eigen::VectorXd::Constant(2, 1.0));
  context->EvalOutputs();
  EXPECT_EQ(context->GetOutput(y), Eigen::VectorXd::Constant(2, 4.0));
  // A nested diagram cannot make its own context.
  EXPECT_THROW(first->CreateDefaultContext(), DiagramError);
}

TEST(DiagramBuilderTest, UnconnectedInputInsideNestedDiagramIsNamed) {
  DiagramBuilder inner_b("inner");
  auto* a = inner_b.AddSystem<Pass>("a");
  inner_b.ExportInput(a->u_, "in");
  auto inner = inner_b.Build();
  DiagramBuilder outer_b("outer");
  outer_b.AddSystem(std::move(inner));
  EXPECT_THAT(ErrorOf([&] { outer_b.Build(); }), HasSubstr("inner.in"));
}

TEST(DiagramBuilderTest, BuildTwiceIsRefused) {
  DiagramBuilder b("d");
  b.AddSystem<Source2>("s", Eigen::Vector2d(1, 2));
  b.Build();
  EXPECT_THROW(b.Build(), DiagramError);
}

}  // namespace
}  // namespace forcesync::systems
