#pragma once

// Small blocks used only by the simulator tests.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"

namespace forcesync::systems::test {

/// x' = A x for a constant square matrix A; output y = x.
class LinearOde final : public LeafSystem {
 public:
  LinearOde(std::string name, Eigen::MatrixXd a, Eigen::VectorXd x0)
      : LeafSystem(std::move(name)), a_(std::move(a)) {
    DeclareContinuousState(x0);
    y_ = DeclareOutputPort<Eigen::VectorXd>(
        "y",
        [this](const Context& c, Eigen::VectorXd* y) {
          const auto x = continuous_state(c);
          for (size_t i = 0; i < x.size(); ++i) (*y)[i] = x[i];
        },
        Feedthrough::None(), Eigen::VectorXd::Zero(x0.size()));
  }
  void DoCalcTimeDerivatives(const Context& c, std::span<double> d) const override {
    const auto x = continuous_state(c);
    Eigen::Map<const Eigen::VectorXd> xv(x.data(), x.size());
    Eigen::Map<Eigen::VectorXd>(d.data(), d.size()).noalias() = a_ * xv;
  }
  OutputPort<Eigen::VectorXd> y_;

 private:
  Eigen::MatrixXd a_;
};

/// Continuous plant x' = u (scalar), y = x.
class ScalarIntegrator final : public LeafSystem {
 public:
  ScalarIntegrator(std::string name, double x0) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort<double>("u");
    DeclareContinuousState(Eigen::VectorXd::Constant(1, x0));
    y_ = DeclareOutputPort<double>(
        "y", [this](const Context& c, double* y) { *y = continuous_state(c)[0]; },
        Feedthrough::None());
  }
  void DoCalcTimeDerivatives(const Context& c, std::span<double> d) const override {
    d[0] = EvalInput(c, u_);
  }
  InputPort<double> u_;
  OutputPort<double> y_;
};

/// Discrete controller u_k = −K·y(t_k), held between samples.
class SampledGain final : public LeafSystem {
 public:
  SampledGain(std::string name, double k, double period, double offset = 0.0)
      : LeafSystem(std::move(name)) {
    y_in_ = DeclareInputPort<double>("y");
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(period, offset, [this, k](const Context& c, std::span<double> x) {
      x[0] = -k * EvalInput(c, y_in_);
    });
    u_ = DeclareOutputPort<double>(
        "u", [this](const Context& c, double* u) { *u = discrete_state(c)[0]; },
        Feedthrough::None());
  }
  InputPort<double> y_in_;
  OutputPort<double> u_;
};

/// Records (time, input) at each of its updates into a shared journal, tagged with `id`.
class Recorder final : public LeafSystem {
 public:
  struct Entry {
    int id;
    double time;
    double input;
  };
  Recorder(std::string name, int id, double period, double offset, std::vector<Entry>* journal)
      : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort<double>("u");
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(period, offset,
                                  [this, id, journal](const Context& c, std::span<double> x) {
                                    journal->push_back({id, c.time(), EvalInput(c, u_)});
                                    x[0] += 1.0;
                                  });
    y_ = DeclareOutputPort<double>(
        "y", [this](const Context& c, double* y) { *y = discrete_state(c)[0]; },
        Feedthrough::None());
  }
  InputPort<double> u_;
  OutputPort<double> y_;
};

/// Outputs t (a clock); has no input.
class Clock final : public LeafSystem {
 public:
  explicit Clock(std::string name) : LeafSystem(std::move(name)) {
    y_ = DeclareOutputPort<double>(
        "y", [](const Context& c, double* y) { *y = c.time(); }, Feedthrough::None());
  }
  OutputPort<double> y_;
};

/// y = u, or NaN once t ≥ t_bad.
class PoisonAfter final : public LeafSystem {
 public:
  PoisonAfter(std::string name, double t_bad) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort<double>("u");
    y_ = DeclareOutputPort<double>(
        "y",
        [this, t_bad](const Context& c, double* y) {
          *y = c.time() >= t_bad ? std::numeric_limits<double>::quiet_NaN() : EvalInput(c, u_);
        },
        Feedthrough::All());
  }
  InputPort<double> u_;
  OutputPort<double> y_;
};

/// x' = u (x(0) = 1) under u_k = −K x(t_k) held, sampled every `period`: the smallest
/// sampled-data loop, x_{k+1} = (1 − K·period) x_k.
struct SampledLoop {
  SampledLoop(double gain, double period) {
    DiagramBuilder b("loop");
    plant = b.AddSystem<ScalarIntegrator>("plant", 1.0);
    controller = b.AddSystem<SampledGain>("ctrl", gain, period);
    b.Connect(plant->y_, controller->y_in_);
    b.Connect(controller->u_, plant->u_);
    diagram = b.Build();
  }
  std::unique_ptr<Diagram> diagram;
  ScalarIntegrator* plant = nullptr;
  SampledGain* controller = nullptr;
};

/// clock → Recorder "rec" (id 1) updating at offset + k·period: the smallest diagram with one
/// periodic update.
struct ClockedRecorder {
  ClockedRecorder(double period, double offset, std::vector<Recorder::Entry>* journal) {
    DiagramBuilder b("d");
    clock = b.AddSystem<Clock>("clock");
    recorder = b.AddSystem<Recorder>("rec", 1, period, offset, journal);
    b.Connect(clock->y_, recorder->u_);
    diagram = b.Build();
  }
  std::unique_ptr<Diagram> diagram;
  Clock* clock = nullptr;
  Recorder* recorder = nullptr;
};

}  // namespace forcesync::systems::test
