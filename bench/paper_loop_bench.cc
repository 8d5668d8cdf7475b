// Google Benchmarks of the paper's closed loop against the hand-fused reference loop
// (bench/reference), in one process so the ratios are measured under the same load:
// - FusedReference/periodic_learning: RunFused of reference::PaperCase (closed-form arm, RK4
//   h = 1e-4 s, 20 s), recording its 22 signals at every tick and computing its metrics.
// - Framework/periodic_learning_closed_form_rk4: the same case through the block diagram
//   (study::RunLoop of the arm's rig: its loop + Simulator), closed-form arm, rk4 with the same
//   step, logging its
//   trajectory columns at every tick (log.period = 1 ms) and computing its metrics: the same
//   work as the fused loop (no monitor runs: monitor.lyapunov is off by default, and Theorem 1 is
//   watched only on adaptive point-to-point runs).
// - Framework/periodic_learning_simbody_<integrator>: the default path (Simbody arm).
// - Framework/right_hand_sides_only_closed_form: the 820 k right-hand sides of that run alone.
// The ratio Framework / FusedReference is the framework's cost over the lower bound.
//
//   ./build/bench/paper_loop_bench --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include "bench/reference/fused_reference.h"
#include "diagrams/arm_config.h"
#include "rigs/arm_rig.h"
#include "study/loop_run.h"
#include "systems/framework/flat_system.h"
#include "systems/framework/leaf_system.h"

namespace forcesync {
namespace {

void FusedReference(benchmark::State& state) {
  // PaperCase sets the case's nominal duration (20 s): a bare FusedConfig runs 15 s (the
  // point-to-point default), which made this reference do 3/4 of the framework's work.
  const reference::FusedConfig config =
      reference::PaperCase(reference::Scenario::kPeriodic, reference::Controller::kLearning);
  for (auto _ : state) {
    reference::FusedResult r = reference::RunFused(config);
    benchmark::DoNotOptimize(r.f.back());
  }
}
BENCHMARK(FusedReference)->Name("FusedReference/periodic_learning")->Unit(benchmark::kMillisecond);

const rigs::ArmRig kArm;

diagrams::ArmConfig PeriodicLearning(plants::ArmBackend backend) {
  diagrams::ArmConfig config;
  config.loop.scenario = diagrams::Scenario::kPeriodic;
  config.loop.law = "learning";
  config.arm.backend = backend;
  return config;
}

void Framework(benchmark::State& state, plants::ArmBackend backend, const char* integrator) {
  diagrams::ArmConfig config = PeriodicLearning(backend);
  config.loop.integrator = systems::ParseIntegratorKind(integrator);
  config.loop.settings.fixed_step = 1e-4;
  long rhs = 0, steps = 0;
  for (auto _ : state) {
    study::RunResult r = study::RunLoop(kArm, config);
    benchmark::DoNotOptimize(r.force.rms);
    rhs = r.stats.rhs_evaluations;
    steps = r.stats.steps;
  }
  state.counters["rhs"] = static_cast<double>(rhs);
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK_CAPTURE(Framework, periodic_learning_closed_form_rk4, plants::ArmBackend::kClosedForm,
                  "rk4")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Framework, periodic_learning_simbody_cvode_adams, plants::ArmBackend::kSimbody,
                  "cvode-adams")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Framework, periodic_learning_simbody_cvode_bdf, plants::ArmBackend::kSimbody,
                  "cvode-bdf")
    ->Unit(benchmark::kMillisecond);

// The right-hand sides alone: what the Simulator does in each of the 820 k evaluations of the
// periodic/learning run above (time and continuous state into the context, the outputs that the
// derivatives read, the arm's derivatives), through the public API, at RK4's pattern of instants
// (t, t + h/2 twice, t + h) with a new state each time. Its time against FusedReference's is the
// floor the in-process ratio cannot go below while events, integrator and logging are on top.
void FrameworkRightHandSides(benchmark::State& state) {
  const diagrams::ArmConfig config = PeriodicLearning(plants::ArmBackend::kClosedForm);
  const diagrams::ClosedLoop loop = kArm.BuildLoop(config);
  const std::unique_ptr<systems::Context> context = loop.diagram->CreateDefaultContext();
  const systems::FlatSystem& flat = context->flat();
  const systems::LeafSystem& arm = *flat.leaves()[flat.continuous_leaves().at(0)].system;
  constexpr int kSteps = 205'000;  // 20 s at h = 1e-4 s, plus one evaluation per tick
  constexpr double kStep = 1e-4;
  const double stage_time[4] = {0.0, 0.5 * kStep, 0.5 * kStep, kStep};
  Eigen::Vector4d x(0.3, 1.2, 0.0, 0.0);
  Eigen::Vector4d xdot;
  for (auto _ : state) {
    for (int step = 0; step < kSteps; ++step) {
      for (int stage = 0; stage < 4; ++stage) {
        context->SetTime(step * kStep + stage_time[stage]);
        context->mutable_continuous_state() = x;
        context->EvalDerivativeInputs();
        arm.DoCalcTimeDerivatives(*context, std::span<double>(xdot.data(), 4));
        x += 1e-6 * xdot;
      }
    }
    benchmark::DoNotOptimize(x);
  }
  state.counters["ns_per_rhs"] = benchmark::Counter(
      4.0 * kSteps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(FrameworkRightHandSides)
    ->Name("Framework/right_hand_sides_only_closed_form")
    ->Unit(benchmark::kMillisecond);

// Building the loop and its context, as a sweep does for every run.
void BuildLoopAndContext(benchmark::State& state, plants::ArmBackend backend, const char* law) {
  diagrams::ArmConfig config = PeriodicLearning(backend);
  config.loop.law = law;
  for (auto _ : state) {
    diagrams::ClosedLoop loop = kArm.BuildLoop(config);
    auto context = loop.diagram->CreateDefaultContext();
    benchmark::DoNotOptimize(context->num_dynamic_states());
  }
}
BENCHMARK_CAPTURE(BuildLoopAndContext, adaptive_closed_form, plants::ArmBackend::kClosedForm,
                  "adaptive")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BuildLoopAndContext, learning_closed_form, plants::ArmBackend::kClosedForm,
                  "learning")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BuildLoopAndContext, adaptive_simbody, plants::ArmBackend::kSimbody, "adaptive")
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace forcesync

BENCHMARK_MAIN();
