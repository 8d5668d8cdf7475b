#pragma once

#include <memory>

#include "diagrams/arm_config.h"
#include "diagrams/closed_loop.h"
#include "diagrams/stability_monitors.h"
#include "diagrams/stability_report.h"
#include "plants/perfect_tracking_axis.h"
#include "systems/framework/diagram.h"
#include "systems/simulation/simulation_status.h"

namespace forcesync::diagrams {

/// The paper's outer loop with perfect tracking (x = x_d, the assumption of Theorems 1–3): the
/// same sampler, impedance filter, estimator block (the law config.loop.law names, its ĉ_h sign
/// and robust variants) and rest position as the arm controller, but instead of the shaper, the
/// inverse kinematics, the inner loop and the arm, an axis without dynamics
/// (plants::PerfectTrackingAxis) that the driver (RunPerfectTrackingCase) places, at every tick,
/// where that tick's own command puts it:
///
///   intention ─▶ HumanLimb "human" ─f─▶ MeasurementSampler "sensor" ─f, x, ẋ─▶ outer loop ─▶ x_d
///                    ▲ x, ẋ                                                   (AddOuterLoop)
///   PerfectTrackingAxis "servo" ┘ ◀── set by the driver so that x_k = x_d,k, ẋ_k = (x_k −
///   x_k−1)/dt
///
/// This is the implicit (backward-Euler-consistent) discretisation of x(t) ≡ x_d(t); the only
/// errors left against the continuous-time proofs are those of sampling f and of the laws'
/// forward-Euler updates, both O(dt). Signals are piecewise constant between ticks, so the
/// monitors integrate them as held (LoopSignals::held_signals). Here the corrected reading of
/// (28)/(36)/(40) must hold up to O(dt), while the paper's reading must not
/// (docs/stability_analysis.md, "Lyapunov monitors"). Uses config's human, intention, impedance,
/// estimator and controller-period keys; the arm (except its start pose), shaper, inner loop and
/// sensor keys are ignored; an adapting human (human.adaptation_rate > 0) is refused (it has
/// continuous state, which the tick-by-tick driver does not integrate).
struct PerfectTrackingLoop {
  std::unique_ptr<systems::Diagram> diagram;
  ArmConfig config;
  LoopSignals signals;
  const plants::PerfectTrackingAxis* axis = nullptr;  ///< the block the driver places
  systems::OutputPort<double> force;                  ///< the limb's f [N]
  systems::OutputPort<double> intention;              ///< x_h [m]
  systems::OutputPort<double> command;                ///< x_d [m]
  systems::OutputPort<Eigen::Vector2d> tip_position;
  systems::OutputPort<control::IntentionEstimate> estimate;  ///< invalid for impedance
};

/// Builds the idealised loop of `config` (std::invalid_argument / systems::ParameterError for bad
/// values, as the arm's loop).
PerfectTrackingLoop BuildPerfectTrackingLoop(const ArmConfig& config);

/// A run of the idealised loop with the Lyapunov monitors on (whatever monitor.lyapunov says).
struct PerfectTrackingResult {
  systems::SimulationStatus status;
  StabilityReport stability;
  double final_force = 0.0;  ///< f at the end [N]
  double final_x = 0.0;      ///< x at the end [m]
  /// The largest |x_d,k − x_k| left by the per-tick solve [m] (the tracking is perfect up to it):
  /// ~1e-13 where x_d,k(x) is smooth; where an sgn term of (16) switches between the two trials,
  /// x_d,k(x) jumps across x, there is no root, and this is the jump (measured 1.8e-5 m with the
  /// corrected ĉ_h law on the adaptive point-to-point case).
  double max_tracking_residual = 0.0;
  int max_iterations = 0;  ///< the most secant iterations one tick needed
};
/// Runs the loop tick by tick (systems::EventExecutor): at tick k it solves x_d,k(x) = x for the
/// axis position x by secant iterations on a scratch copy of the context (each trial runs the
/// tick's events from the state before it), places the axis there, runs the tick and calls the
/// monitors. Throws std::invalid_argument for an adapting human (see PerfectTrackingLoop).
PerfectTrackingResult RunPerfectTrackingCase(const ArmConfig& config);

}  // namespace forcesync::diagrams
