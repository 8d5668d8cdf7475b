// Google Benchmarks of the framework's own costs:
// - PassThrough3: evaluating a chain of three pass-through blocks of width 7 (Drake's framework
//   benchmark of the same name measured ≈ 490 ns per evaluation, Drake PR #15421; target ≤ 25 ns).
// - SimulatorStep/<integrator>: one simulator step of a 20-state diagram (ten coupled
//   mass-spring-dampers, 2 states each, driven through a 1 kHz discrete controller).
//
//   ./build/bench/framework_bench --benchmark_min_time=0.5

#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/simulation/simulator.h"

namespace forcesync::systems {
namespace {

using Vector7 = Eigen::Matrix<double, 7, 1>;

/// y = u for a 7-vector.
class PassThrough final : public LeafSystem {
 public:
  explicit PassThrough(std::string name) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort<Vector7>("u");
    y_ = DeclareOutputPort<Vector7>(
        "y", [this](const Context& c, Vector7* y) { *y = EvalInput(c, u_); }, Feedthrough::All());
  }
  InputPort<Vector7> u_;
  OutputPort<Vector7> y_;
};

void PassThrough3(benchmark::State& state) {
  DiagramBuilder b("chain");
  auto* p1 = b.AddSystem<PassThrough>("p1");
  auto* p2 = b.AddSystem<PassThrough>("p2");
  auto* p3 = b.AddSystem<PassThrough>("p3");
  b.Connect(p1->y_, p2->u_);
  b.Connect(p2->y_, p3->u_);
  auto u = b.ExportInput(p1->u_, "u");
  auto y = b.ExportOutput(p3->y_, "y");
  auto diagram = b.Build();
  auto context = diagram->CreateDefaultContext();
  Vector7 value = Vector7::LinSpaced(1.0, 7.0);
  for (auto _ : state) {
    value[0] += 1.0;
    context->FixInputPort(u, value);
    context->EvalOutputs();
    benchmark::DoNotOptimize(context->GetOutput(y)[0]);
  }
}
BENCHMARK(PassThrough3);

/// Ten masses in a chain, each joined to the next by a spring-damper; input: force on mass 0.
class MassChain final : public LeafSystem {
 public:
  static constexpr int kMasses = 10;
  explicit MassChain(std::string name) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort<double>("force");
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2 * kMasses);
    x0[kMasses - 1] = 0.1;
    DeclareContinuousState(x0);
    y_ = DeclareOutputPort<double>(
        "position0", [this](const Context& c, double* y) { *y = continuous_state(c)[0]; },
        Feedthrough::None());
  }
  void DoCalcTimeDerivatives(const Context& c, std::span<double> d) const override {
    const auto x = continuous_state(c);
    const double k = 40.0, b = 0.3, m = 1.0;
    for (int i = 0; i < kMasses; ++i) {
      double f = i == 0 ? EvalInput(c, u_) - k * x[0] - b * x[kMasses] : 0.0;
      if (i > 0) f += -k * (x[i] - x[i - 1]) - b * (x[kMasses + i] - x[kMasses + i - 1]);
      if (i + 1 < kMasses) f += -k * (x[i] - x[i + 1]) - b * (x[kMasses + i] - x[kMasses + i + 1]);
      d[i] = x[kMasses + i];
      d[kMasses + i] = f / m;
    }
  }
  InputPort<double> u_;
  OutputPort<double> y_;
};

/// u_k = −K y_k at 1 kHz, held.
class DiscretePGain final : public LeafSystem {
 public:
  explicit DiscretePGain(std::string name) : LeafSystem(std::move(name)) {
    y_ = DeclareInputPort<double>("y");
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(1e-3, 0.0, [this](const Context& c, std::span<double> x) {
      x[0] = -5.0 * EvalInput(c, y_);
    });
    u_ = DeclareOutputPort<double>(
        "u", [this](const Context& c, double* u) { *u = discrete_state(c)[0]; },
        Feedthrough::None());
  }
  InputPort<double> y_;
  OutputPort<double> u_;
};

void SimulatorStep(benchmark::State& state, IntegratorKind kind) {
  DiagramBuilder b("chain");
  auto* plant = b.AddSystem<MassChain>("plant");
  auto* ctrl = b.AddSystem<DiscretePGain>("ctrl");
  b.Connect(plant->y_, ctrl->y_);
  b.Connect(ctrl->u_, plant->u_);
  auto diagram = b.Build();
  SimulatorConfig config;
  config.integrator = kind;
  config.settings.rtol = 1e-6;
  config.settings.atol = 1e-9;
  config.settings.fixed_step = 1e-4;
  Simulator sim(*diagram, config);
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    benchmark::DoNotOptimize(sim.AdvanceTo(t).outcome);
  }
  const long steps = sim.stats().steps;
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["time_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["rhs_per_step"] =
      static_cast<double>(sim.stats().rhs_evaluations) / static_cast<double>(steps);
}
BENCHMARK_CAPTURE(SimulatorStep, cvode_adams, IntegratorKind::kCvodeAdams);
BENCHMARK_CAPTURE(SimulatorStep, cvode_bdf, IntegratorKind::kCvodeBdf);
BENCHMARK_CAPTURE(SimulatorStep, dopri5, IntegratorKind::kDopri5);
BENCHMARK_CAPTURE(SimulatorStep, rk4, IntegratorKind::kRk4);

}  // namespace
}  // namespace forcesync::systems

BENCHMARK_MAIN();
