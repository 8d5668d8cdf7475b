// mass_spring_damper: a continuous plant under a 1 kHz discrete PD controller tracking a sine,
// simulated with each integrator. The smallest complete forcesync program: copy it.
//
//   reference ──(r, ṙ)──▶ [+−] ──(e, ė)──▶ DiscretePd ──▶ Saturation ──u──▶ MassSpringDamper ──┐
//   (SineSource)            ▲               (1 kHz)        (±10 N)                            │
//                           └───────────────────────── (x, ẋ) ────────────────────────────────┘
//
// Usage: mass_spring_damper [output_dir]   (default ".")
// Writes <output_dir>/msd_<integrator>.csv (columns t, r, x, v, u) for cvode-adams, cvode-bdf,
// dopri5 and rk4, prints each run's statistics and the largest position difference between them.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/adder.h"
#include "systems/primitives/saturation.h"
#include "systems/primitives/sine_source.h"
#include "systems/simulation/logger.h"
#include "systems/simulation/simulator.h"

namespace msd {

using forcesync::systems::Context;
using forcesync::systems::Feedthrough;
using forcesync::systems::InputPort;
using forcesync::systems::OutputPort;
namespace systems = forcesync::systems;
namespace primitives = forcesync::primitives;

/// Mass-spring-damper (continuous):  m ẍ + c ẋ + k x = u.
///
///        ┌──────────────────┐
///   u ──▶│ MassSpringDamper │──▶ state        u: double [N];  state: Vector2d (x [m], ẋ [m/s])
///        └──────────────────┘
/// State: x, v (2 continuous). No direct feedthrough.
/// Parameters "m" [kg] > 0, "c" [N·s/m] ≥ 0, "k" [N/m] ≥ 0.
class MassSpringDamper final : public systems::LeafSystem {
 public:
  MassSpringDamper(std::string name, double m, double c, double k) : LeafSystem(std::move(name)) {
    const std::string label = "MassSpringDamper '" + this->name() + "'";
    systems::CheckPositive(label + ": m [kg]", m);
    systems::CheckNonNegative(label + ": c [N s/m]", c);
    systems::CheckNonNegative(label + ": k [N/m]", k);
    u_ = DeclareInputPort<double>("u");
    m_ = DeclareNumericParameter("m", m, 1e-9, 1e9, "kg");
    c_ = DeclareNumericParameter("c", c, 0.0, 1e9, "N s/m");
    k_ = DeclareNumericParameter("k", k, 0.0, 1e12, "N/m");
    DeclareContinuousState(Eigen::Vector2d::Zero(), {"x", "v"});
    state_ = DeclareOutputPort<Eigen::Vector2d>(
        "state", [this](const Context& ctx, Eigen::Vector2d* y) { *y = continuous_state<2>(ctx); },
        Feedthrough::None());
  }
  void DoCalcTimeDerivatives(const Context& ctx, std::span<double> d) const override {
    const auto s = continuous_state<2>(ctx);
    d[0] = s[1];
    d[1] = (EvalInput(ctx, u_) - parameter(ctx, c_) * s[1] - parameter(ctx, k_) * s[0]) /
           parameter(ctx, m_);
  }
  const InputPort<double>& get_input() const { return u_; }
  const OutputPort<Eigen::Vector2d>& get_state_output() const { return state_; }

 private:
  InputPort<double> u_;
  OutputPort<Eigen::Vector2d> state_;
  int m_, c_, k_;
};

/// Discrete PD controller: every `period`, u_k = kp·e_k + kd·ė_k, held until the next tick.
///
///          ┌────────────┐
///   err ──▶│ DiscretePd │──▶ u        err: Vector2d (e [m], ė [m/s]);  u: double [N]
///          └────────────┘
/// State: u (1 discrete, 0 before the first tick). No direct feedthrough: u is held, so the output
/// changes only at ticks (time-invariant). Parameters "kp" [N/m] ≥ 0, "kd" [N·s/m] ≥ 0;
/// period [s] > 0.
class DiscretePd final : public systems::LeafSystem {
 public:
  DiscretePd(std::string name, double period, double kp, double kd) : LeafSystem(std::move(name)) {
    const std::string label = "DiscretePd '" + this->name() + "'";
    systems::CheckPositive(label + ": period [s]", period);
    systems::CheckNonNegative(label + ": kp [N/m]", kp);
    systems::CheckNonNegative(label + ": kd [N s/m]", kd);
    err_ = DeclareInputPort<Eigen::Vector2d>("err");
    kp_ = DeclareNumericParameter("kp", kp, 0.0, 1e12, "N/m");
    kd_ = DeclareNumericParameter("kd", kd, 0.0, 1e12, "N s/m");
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclarePeriodicDiscreteUpdate(period, 0.0, [this](const Context& ctx, std::span<double> x) {
      const Eigen::Vector2d& e = EvalInput(ctx, err_);
      x[0] = parameter(ctx, kp_) * e[0] + parameter(ctx, kd_) * e[1];
    });
    u_ = DeclareOutputPort<double>(
        "u", [this](const Context& ctx, double* u) { *u = discrete_state(ctx)[0]; },
        Feedthrough::None().TimeInvariant());
  }
  const InputPort<Eigen::Vector2d>& get_input() const { return err_; }
  const OutputPort<double>& get_output() const { return u_; }

 private:
  InputPort<Eigen::Vector2d> err_;
  OutputPort<double> u_;
  int kp_, kd_;
};

/// The closed loop and the ports worth logging.
struct Loop {
  std::unique_ptr<systems::Diagram> diagram;
  OutputPort<Eigen::Vector2d> reference, state;
  OutputPort<double> force;
};

Loop BuildLoop() {
  constexpr double kAmplitude = 0.1, kOmega = 2 * std::numbers::pi * 0.5;  // 0.1 m at 0.5 Hz
  systems::DiagramBuilder builder("mass_spring_damper");
  // (r, ṙ) = (A sin ωt, Aω cos ωt): one 2-vector sine with per-component amplitude and phase.
  auto* reference = builder.AddSystem<primitives::SineSource<Eigen::Vector2d>>(
      "reference", Eigen::Vector2d(kAmplitude, kAmplitude * kOmega),
      Eigen::Vector2d::Constant(kOmega), Eigen::Vector2d(0.0, std::numbers::pi / 2));
  auto* error = builder.AddSystem<primitives::Adder<Eigen::Vector2d>>("error", "+-");
  auto* pd = builder.AddSystem<DiscretePd>("pd", 1e-3, 400.0, 40.0);
  auto* limit = builder.AddSystem<primitives::Saturation<double>>("limit", -10.0, 10.0);
  auto* plant = builder.AddSystem<MassSpringDamper>("plant", 1.0, 0.5, 20.0);
  builder.Connect(reference->get_output(), error->get_input(0));
  builder.Connect(plant->get_state_output(), error->get_input(1));
  builder.Connect(error->get_output(), pd->get_input());
  builder.Connect(pd->get_output(), limit->get_input());
  builder.Connect(limit->get_output(), plant->get_input());
  return {builder.Build(), reference->get_output(), plant->get_state_output(), limit->get_output()};
}

}  // namespace msd

int main(int argc, char** argv) {
  namespace systems = forcesync::systems;
  const std::filesystem::path out_dir = argc > 1 ? argv[1] : ".";
  constexpr double kDuration = 5.0;  // [s]
  try {
    std::filesystem::create_directories(out_dir);
    const msd::Loop loop = msd::BuildLoop();
    const std::vector<systems::IntegratorKind> kinds = {
        systems::IntegratorKind::kCvodeAdams, systems::IntegratorKind::kCvodeBdf,
        systems::IntegratorKind::kDopri5, systems::IntegratorKind::kRk4};
    std::vector<std::vector<double>> positions;

    std::cout << "integrator    steps  rhs_evals  events  restarts  wall_time[ms]\n";
    for (systems::IntegratorKind kind : kinds) {
      systems::SimulatorConfig config;
      config.integrator = kind;
      config.settings.rtol = 1e-8;
      config.settings.atol = 1e-10;
      config.settings.fixed_step = 1e-4;  // rk4 only
      systems::Simulator sim(*loop.diagram, config);
      systems::Logger log(1e-3);
      log.AddPort(loop.reference, "", {"r", "rdot"});
      log.AddPort(loop.state, "", {"x", "v"});
      log.AddPort(loop.force, "u");
      sim.AddLogger(&log);

      const systems::SimulationStatus status = sim.AdvanceTo(kDuration);
      const std::string name(systems::IntegratorKindName(kind));
      log.WriteCsv((out_dir / ("msd_" + name + ".csv")).string());
      if (!status.ok()) {
        std::cerr << name << ": " << status.message << "\n";
        return 1;
      }
      const systems::SimulatorStats& s = sim.stats();
      std::printf("%-12s %6ld %10ld %7ld %9ld %14.1f\n", name.c_str(), s.steps, s.rhs_evaluations,
                  s.events, s.integrator_restarts, 1e3 * s.wall_time);
      positions.push_back(log.Column("x"));
    }

    double max_diff = 0.0;
    for (size_t a = 0; a < positions.size(); ++a)
      for (size_t b = a + 1; b < positions.size(); ++b)
        for (size_t i = 0; i < std::min(positions[a].size(), positions[b].size()); ++i)
          max_diff = std::max(max_diff, std::abs(positions[a][i] - positions[b][i]));
    std::cout << "max |x_a - x_b| over all integrator pairs and samples: " << max_diff << " m\n"
              << "CSV files written to " << out_dir.string() << "\n";
  } catch (const systems::ParameterError& e) {  // bad configuration
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
