#pragma once

// The bumpless check of a live parameter change, against the real Simulator (tests of control/
// and systems/primitives/): the same diagram is run twice, once unchanged and once with one
// parameter changed at a tick (ParameterTuner, as a live client or --set-at does), and the
// difference d_k of every logged output between the two runs is looked at tick by tick:
//  - up to the tick of the change the runs are identical;
//  - the change has an effect (max |d| > 0 after it);
//  - no single tick carries more than `max_step_fraction` of the effect:
//    max_k |d_k − d_{k−1}| ≤ max_step_fraction · max_k |d_k| — a jump at once would carry all of
//    it in one tick (fraction 1), a ramp over N ticks about 1/N, a change the state absorbs a
//    small part that grows with the dynamics.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/parameter_tuner.h"
#include "systems/primitives/constant_source.h"
#include "systems/primitives/zero_order_hold.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"

namespace forcesync::test {

struct BumplessCase {
  std::string label;
  /// Adds the block and what feeds it, and the block's outputs to the logger.
  std::function<void(systems::DiagramBuilder&, systems::Logger&)> build;
  std::string parameter;  ///< full name ("block.k")
  double new_value;
};

inline void PrintTo(const BumplessCase& c, std::ostream* os) {
  *os << c.label << " (" << c.parameter << " → " << c.new_value << ")";
}

struct BumplessResult {
  double max_difference = 0.0;  ///< max |d| after the change, over every column
  double max_step = 0.0;        ///< max |d_k − d_{k−1}|
  std::string column;           ///< the column with the largest step fraction
  bool identical_before = true;
};

inline BumplessResult RunBumplessCase(const BumplessCase& c, double t_change = 0.5,
                                      double t_end = 0.9, double tick = 1e-3) {
  auto run = [&](bool change, std::unique_ptr<systems::Logger>* log_out) {
    systems::DiagramBuilder b("loop");
    auto log = std::make_unique<systems::Logger>(tick);
    c.build(b, *log);
    // The controller's clock: an algebraic block (a setpoint law) runs inside a diagram that ticks
    // at `tick`; the tuner applies changes at ticks.
    auto* clock_in = b.AddSystem<primitives::ConstantSource<double>>("clock_source", 0.0);
    auto* clock = b.AddSystem<primitives::ZeroOrderHold<double>>("clock", tick);
    b.Connect(clock_in->get_output(), clock->get_input());
    auto diagram = b.Build();
    systems::SimulatorConfig config;
    config.integrator = systems::IntegratorKind::kRk4;
    config.settings.fixed_step = tick / 4;
    systems::Simulator sim(*diagram, config);
    systems::ParameterTuner tuner(&sim.context(), tick);
    if (change) tuner.Schedule(t_change, c.parameter, c.new_value);
    sim.SetParameterTuner(&tuner);
    sim.AddLogger(log.get());
    const systems::SimulationStatus s = sim.AdvanceTo(t_end);
    EXPECT_TRUE(s.ok()) << c.label << ": " << s.message;
    if (change) {
      EXPECT_EQ(tuner.changes().size(), 1u) << c.label;
    }
    *log_out = std::move(log);
  };
  std::unique_ptr<systems::Logger> a, b;
  run(false, &a);
  run(true, &b);
  BumplessResult r;
  double worst_fraction = -1.0;
  for (int col = 1; col < a->num_columns(); ++col) {
    double max_d = 0.0, max_step = 0.0, previous = 0.0;
    for (int row = 0; row < a->num_rows(); ++row) {
      const double t = a->at(row, 0);
      const double d = b->at(row, col) - a->at(row, col);
      if (t < t_change - tick / 2) {
        r.identical_before = r.identical_before && d == 0.0;
      } else {
        max_d = std::max(max_d, std::abs(d));
        max_step = std::max(max_step, std::abs(d - previous));
      }
      previous = d;
    }
    const double fraction = max_d > 0.0 ? max_step / max_d : 0.0;
    r.max_difference = std::max(r.max_difference, max_d);
    if (fraction > worst_fraction) {
      worst_fraction = fraction;
      r.max_step = max_step;
      r.column = a->column_names()[col];
    }
  }
  return r;
}

/// The check: identical before, an effect after, no tick with more than max_step_fraction of it.
inline void ExpectBumpless(const BumplessCase& c, double max_step_fraction = 0.2) {
  const BumplessResult r = RunBumplessCase(c);
  EXPECT_TRUE(r.identical_before) << c.label << ": the runs differ before the change";
  EXPECT_GT(r.max_difference, 0.0) << c.label << ": the change has no effect on the outputs";
  const double fraction = r.max_difference > 0.0 ? r.max_step / r.max_difference : 0.0;
  EXPECT_LE(fraction, max_step_fraction)
      << c.label << ": column " << r.column << " steps by " << r.max_step << " in one tick, "
      << fraction * 100 << " % of the change's effect " << r.max_difference;
}

}  // namespace forcesync::test
