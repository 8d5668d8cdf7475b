// Google Benchmarks of the paper's closed loop against the hand-fused reference loop
// (bench/reference), in one process so the ratios are measured under the same load:
// - FusedReference/periodic_learning: RunFused of reference::PaperCase (closed-form arm, RK4
//   h = 1e-4 s, 20 s), recording its 22 signals at every tick and computing its metrics.
// - Framework/periodic_learning_closed_form_rk4: the same case through the block diagram
//   (RunPaperCase: PaperLoop + Simulator), closed-form arm, rk4 with the same step, logging its
//   trajectory columns at every tick (log.period = 1 ms) and computing its metrics: the same
//   work as the fused loop (no monitor runs: monitor.lyapunov is off by default, and Theorem 1 is
//   watched only on adaptive point-to-point runs).
// - Framework/periodic_learning_simbody_<integrator>: the default path (Simbody arm).
// The ratio Framework / FusedReference is the framework's cost over the lower bound.
//
//   ./build/bench/paper_loop_bench --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include "bench/reference/fused_reference.h"
#include "diagrams/paper_case.h"
#include "diagrams/paper_loop.h"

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

void Framework(benchmark::State& state, plants::ArmBackend backend, const char* integrator) {
  diagrams::PaperLoopConfig config;
  config.scenario = diagrams::Scenario::kPeriodic;
  config.controller = diagrams::Controller::kLearning;
  config.arm.backend = backend;
  config.integrator = systems::ParseIntegratorKind(integrator);
  config.settings.fixed_step = 1e-4;
  long rhs = 0, steps = 0;
  for (auto _ : state) {
    diagrams::PaperCaseResult r = diagrams::RunPaperCase(config);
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

// Building the loop and its context, as a sweep does for every run.
void BuildLoopAndContext(benchmark::State& state, plants::ArmBackend backend,
                         diagrams::Controller controller) {
  diagrams::PaperLoopConfig config;
  config.scenario = diagrams::Scenario::kPeriodic;
  config.controller = controller;
  config.arm.backend = backend;
  for (auto _ : state) {
    diagrams::PaperLoop loop = diagrams::BuildPaperLoop(config);
    auto context = loop.diagram->CreateDefaultContext();
    benchmark::DoNotOptimize(context->num_dynamic_states());
  }
}
BENCHMARK_CAPTURE(BuildLoopAndContext, adaptive_closed_form, plants::ArmBackend::kClosedForm,
                  diagrams::Controller::kAdaptive)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BuildLoopAndContext, learning_closed_form, plants::ArmBackend::kClosedForm,
                  diagrams::Controller::kLearning)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BuildLoopAndContext, adaptive_simbody, plants::ArmBackend::kSimbody,
                  diagrams::Controller::kAdaptive)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace forcesync

BENCHMARK_MAIN();
