#include "systems/primitives/mux.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant_source.h"
#include "systems/primitives/demux.h"
#include "systems/primitives/sine_source.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"

namespace forcesync::primitives {
namespace {

using Mux3 = Mux<double, Eigen::Vector2d, double>;
static_assert(std::is_same_v<Mux3::Output, Eigen::Vector4d>);
static_assert(std::is_same_v<Mux3::InputType<1>, Eigen::Vector2d>);

TEST(MuxTest, StacksScalarsAndVectorsInOrder) {
  systems::DiagramBuilder builder("d");
  auto* a = builder.AddSystem<ConstantSource<double>>("a", 1.0);
  auto* b = builder.AddSystem<ConstantSource<Eigen::Vector2d>>("b", Eigen::Vector2d(2, 3));
  auto* c = builder.AddSystem<SineSource<double>>("c", 1.0, 1.0);
  auto* mux = builder.AddSystem<Mux3>("mux");
  builder.Connect(a->get_output(), mux->get_input<0>());
  builder.Connect(b->get_output(), mux->get_input<1>());
  builder.Connect(c->get_output(), mux->get_input<2>());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.1);
  log.AddPort(mux->get_output(), "y");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  for (int r = 0; r < log.num_rows(); ++r) {
    EXPECT_EQ(log.at(r, 1), 1.0);
    EXPECT_EQ(log.at(r, 2), 2.0);
    EXPECT_EQ(log.at(r, 3), 3.0);
    EXPECT_EQ(log.at(r, 4), std::sin(log.at(r, 0)));
  }
}

TEST(MuxTest, PortsAreNamedAndHaveFeedthrough) {
  Mux3 mux("mux");
  ASSERT_EQ(mux.num_input_ports(), 3);
  EXPECT_EQ(mux.get_input<0>().name(), "u0");
  EXPECT_EQ(mux.get_input<2>().name(), "u2");
  EXPECT_EQ(mux.get_input<1>().base().size(), 2);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(mux.get_output().base().feedthrough().Reads(i));
}

TEST(MuxTest, RoundTripsThroughDemux) {
  using Pieces = Demux<double, Eigen::Vector2d, double>;
  systems::DiagramBuilder builder("d");
  auto* a = builder.AddSystem<SineSource<double>>("a", 1.0, 2.0);
  auto* b = builder.AddSystem<SineSource<Eigen::Vector2d>>("b", 3.0, 1.0, 0.5, -1.0);
  auto* c = builder.AddSystem<ConstantSource<double>>("c", 9.0);
  auto* mux = builder.AddSystem<Mux3>("mux");
  auto* demux = builder.AddSystem<Pieces>("demux");
  builder.Connect(a->get_output(), mux->get_input<0>());
  builder.Connect(b->get_output(), mux->get_input<1>());
  builder.Connect(c->get_output(), mux->get_input<2>());
  builder.Connect(mux->get_output(), demux->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.1);
  log.AddPort(a->get_output(), "a");
  log.AddPort(b->get_output(), "b");
  log.AddPort(c->get_output(), "c");
  log.AddPort(demux->get_output<0>(), "a2");
  log.AddPort(demux->get_output<1>(), "b2");
  log.AddPort(demux->get_output<2>(), "c2");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  ASSERT_EQ(log.num_rows(), 11);
  for (int r = 0; r < log.num_rows(); ++r)
    for (int col = 1; col <= 4; ++col) EXPECT_EQ(log.at(r, col), log.at(r, col + 4));
}

}  // namespace
}  // namespace forcesync::primitives
