// ns per forward-dynamics call of the two arm models (plants/): the closed form and Simbody.
// Each iteration moves the state a little, as an integrator does, so that Simbody cannot reuse a
// realized stage.
#include <benchmark/benchmark.h>

#include <numbers>

#include "plants/simbody_two_link_arm_model.h"
#include "plants/two_link_arm_model.h"

namespace forcesync::plants {
namespace {

template <typename Model>
void ForwardDynamics(benchmark::State& state) {
  const Model arm;
  const Eigen::Vector2d start(-std::numbers::pi / 3.0, 2.0 * std::numbers::pi / 3.0);
  Eigen::Vector2d q = start;
  Eigen::Vector2d qdot(0.3, -0.2);
  const Eigen::Vector2d tau(0.5, -0.1);
  const Eigen::Vector2d F(-2.6, 0.0);
  int step = 0;
  for (auto _ : state) {
    if (++step == 1000) {  // stay near the start pose
      step = 0;
      q = start;
    }
    q += 1e-4 * qdot;
    const Eigen::Vector2d qddot = arm.ForwardDynamics(q, qdot, tau, F);
    benchmark::DoNotOptimize(qddot);
  }
}

template <typename Model>
void TipKinematics(benchmark::State& state) {
  const Model arm;
  Eigen::Vector2d q(-std::numbers::pi / 3.0, 2.0 * std::numbers::pi / 3.0);
  const Eigen::Vector2d qdot(0.3, -0.2);
  for (auto _ : state) {
    q[0] = -q[0];
    benchmark::DoNotOptimize(arm.ForwardKinematics(q));
    benchmark::DoNotOptimize(arm.TipVelocity(q, qdot));
    benchmark::DoNotOptimize(arm.Jacobian(q));
  }
}

BENCHMARK(ForwardDynamics<TwoLinkArmModel>)->Name("ForwardDynamics/ClosedForm");
BENCHMARK(ForwardDynamics<SimbodyTwoLinkArmModel>)->Name("ForwardDynamics/Simbody");
BENCHMARK(TipKinematics<TwoLinkArmModel>)->Name("TipKinematics(X,Xdot,J)/ClosedForm");
BENCHMARK(TipKinematics<SimbodyTwoLinkArmModel>)->Name("TipKinematics(X,Xdot,J)/Simbody");

}  // namespace
}  // namespace forcesync::plants

BENCHMARK_MAIN();
