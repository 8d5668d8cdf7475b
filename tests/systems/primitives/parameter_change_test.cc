// The primitives' tunable parameters keep their outputs continuous across a change during a run
// (tests/support/bumpless_check.h): Gain's k is ramped (y = k u reads it algebraically),
// FirstOrderFilter's τ is absorbed by its state.
#include <gtest/gtest.h>

#include "systems/primitives/first_order_filter.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/sine_source.h"
#include "tests/support/bumpless_check.h"

namespace forcesync::primitives {
namespace {

using systems::DiagramBuilder;
using systems::Logger;
using test::BumplessCase;

void GainOfASine(DiagramBuilder& b, Logger& log) {
  auto* u = b.AddSystem<SineSource<double>>("u", 1.0, 3.0, 0.4);
  auto* k = b.AddSystem<Gain<double>>("gain", 2.0);
  b.Connect(u->get_output(), k->get_input());
  log.AddPort(k->get_output(), "y");
}

void FilterOfASine(DiagramBuilder& b, Logger& log) {
  auto* u = b.AddSystem<SineSource<double>>("u", 1.0, 3.0, 0.4);
  auto* f = b.AddSystem<FirstOrderFilter<double>>("filter", 0.1);
  b.Connect(u->get_output(), f->get_input());
  log.AddPort(f->get_output(), "y");
}

class BumplessPrimitives : public ::testing::TestWithParam<BumplessCase> {};

TEST_P(BumplessPrimitives, OutputContinuousAcrossAChange) { test::ExpectBumpless(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Blocks, BumplessPrimitives,
    ::testing::Values(BumplessCase{"Gain_k", GainOfASine, "gain.k", 5.0},
                      BumplessCase{"FirstOrderFilter_tau", FilterOfASine, "filter.tau", 0.02}),
    [](const ::testing::TestParamInfo<BumplessCase>& info) { return info.param.label; });

}  // namespace
}  // namespace forcesync::primitives
