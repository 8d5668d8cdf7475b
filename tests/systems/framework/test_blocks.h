#pragma once

// Small blocks used only by the framework tests.

#include <Eigen/Core>

#include "systems/framework/leaf_system.h"

namespace forcesync::systems::test {

/// y = a·u (feedthrough) or y = state (no feedthrough, when `feedthrough` is false).
class Pass final : public LeafSystem {
 public:
  explicit Pass(std::string name, bool feedthrough = true, int width = 2)
      : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort<Eigen::VectorXd>("u", Eigen::VectorXd::Zero(width));
    y_ = DeclareOutputPort<Eigen::VectorXd>(
        "y",
        [this, feedthrough](const Context& c, Eigen::VectorXd* y) {
          if (feedthrough)
            *y = 2.0 * EvalInput(c, u_);
          else
            y->setConstant(1.0);
        },
        feedthrough ? Feedthrough::All() : Feedthrough::None(), Eigen::VectorXd::Zero(width));
  }
  InputPort<Eigen::VectorXd> u_;
  OutputPort<Eigen::VectorXd> y_;
};

/// Constant 2-vector source.
class Source2 final : public LeafSystem {
 public:
  Source2(std::string name, Eigen::Vector2d value) : LeafSystem(std::move(name)) {
    y_ = DeclareOutputPort<Eigen::Vector2d>(
        "y", [value](const Context&, Eigen::Vector2d* y) { *y = value; }, Feedthrough::None());
  }
  OutputPort<Eigen::Vector2d> y_;
};

/// Records each update time in its discrete state: xd = [count, last_time, seen_input].
class Ticker final : public LeafSystem {
 public:
  Ticker(std::string name, double period, double offset) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort<double>("u");
    DeclareDiscreteState(Eigen::Vector3d::Zero());
    DeclarePeriodicDiscreteUpdate(period, offset, [this](const Context& c, std::span<double> x) {
      x[0] += 1;
      x[1] = c.time();
      x[2] = EvalInput(c, u_);
    });
    y_ = DeclareOutputPort<double>(
        "y", [this](const Context& c, double* y) { *y = discrete_state(c)[0]; },
        Feedthrough::None());
  }
  InputPort<double> u_;
  OutputPort<double> y_;
};

}  // namespace forcesync::systems::test
