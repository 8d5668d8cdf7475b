#include "systems/primitives/demux.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <type_traits>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant_source.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"

namespace forcesync::primitives {
namespace {

using Split = Demux<Eigen::Vector2d, double, Eigen::Vector3d>;
static_assert(std::is_same_v<Split::Input, Eigen::Matrix<double, 6, 1>>);
static_assert(std::is_same_v<Split::OutputType<2>, Eigen::Vector3d>);

TEST(DemuxTest, SplitsIntoConsecutivePieces) {
  Eigen::Matrix<double, 6, 1> value;
  value << 1, 2, 3, 4, 5, 6;
  systems::DiagramBuilder builder("d");
  auto* source = builder.AddSystem<ConstantSource<Eigen::Matrix<double, 6, 1>>>("source", value);
  auto* split = builder.AddSystem<Split>("split");
  builder.Connect(source->get_output(), split->get_input());
  auto diagram = builder.Build();
  systems::Simulator sim(*diagram);
  systems::Logger log(0.5);
  log.AddPort(split->get_output<0>(), "first");
  log.AddPort(split->get_output<1>(), "second");
  log.AddPort(split->get_output<2>(), "third");
  sim.AddLogger(&log);
  ASSERT_TRUE(sim.AdvanceTo(1.0).ok());
  EXPECT_THAT(log.column_names(), ::testing::ElementsAre("t", "first[0]", "first[1]", "second",
                                                         "third[0]", "third[1]", "third[2]"));
  for (int r = 0; r < log.num_rows(); ++r)
    for (int c = 1; c <= 6; ++c) EXPECT_EQ(log.at(r, c), static_cast<double>(c));
  EXPECT_EQ(sim.context().GetOutput(split->get_output<2>()), Eigen::Vector3d(4, 5, 6));
}

TEST(DemuxTest, PortsAreNamedAndHaveFeedthrough) {
  Split split("split");
  ASSERT_EQ(split.num_output_ports(), 3);
  EXPECT_EQ(split.get_output<0>().name(), "y0");
  EXPECT_EQ(split.get_output<1>().name(), "y1");
  EXPECT_EQ(split.get_output<2>().name(), "y2");
  EXPECT_EQ(split.get_output<2>().base().size(), 3);
  EXPECT_TRUE(split.get_output<1>().base().feedthrough().Reads(0));
}

}  // namespace
}  // namespace forcesync::primitives
