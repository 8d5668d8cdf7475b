#pragma once

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/modal_analysis.h"
#include "analysis/tick_map_jacobian.h"
#include "diagrams/rig_config.h"

namespace forcesync::study {

class RigDefinition;

/// Where a rig's loop is linearised.
enum class OperatingPointKind {
  kAuto,           ///< point-to-point: equilibrium; periodic and arbitrary: periodic orbit
  kEquilibrium,    ///< the one-tick map x_k ↦ x_{k+1} about a fixed point
  kPeriodicOrbit,  ///< the monodromy map x(t0) ↦ x(t0 + T) over one period T of x_h (the rig's
                   ///< RigConfig::IntentionPeriod(): 2π/ω on the arm, intention.period on the
                   ///< wrist)
};

/// Settings of LinearizeLoop. Units SI.
struct LinearizationOptions {
  OperatingPointKind kind = OperatingPointKind::kAuto;
  /// [s] ≥ 0: how long the loop runs before it is linearised (rounded to whole ticks, or up to
  /// whole periods for an orbit); 0 = the config's duration (15 s point-to-point, 20 s periodic).
  /// Not longer: the adaptive laws approach f = 0 only asymptotically, and at f = 0 exactly the
  /// sgn terms of (16) switch — the tick map is smooth only while |f| stays well above what the
  /// perturbations change it by (see TickMapJacobianOptions::relative_step).
  double settle_time = 0.0;
  /// The largest dynamic state linearised (2n runs over the span, an n × n eigenproblem). The
  /// learning law's memory makes its state one entry per tick of a period (4000 at 1 kHz): over
  /// the default the run is refused, naming the cost.
  int max_states = 400;
  /// The operating point counts as a fixed point of the map when the Newton estimate of its
  /// distance to one, max_i |δ_i| / max(1, |x_i|) with (J − I) δ = −(F(x) − x) solved in the
  /// least-squares sense (neutral directions dropped), is at most this.
  double fixed_point_tolerance = 1e-4;
  analysis::TickMapJacobianOptions jacobian;
  analysis::ModalAnalysisOptions modes;
};

/// The linearised closed loop of one config: the operating point, the map's Jacobian and its
/// modes. `stable()` is transversal_radius < 1: every mode that leaves the operating point's set
/// of equilibria (or orbits) shrinks.
struct LoopLinearization {
  std::unique_ptr<diagrams::RigConfig> config;  ///< as linearised (the integrator forced to rk4)
  OperatingPointKind kind = OperatingPointKind::kEquilibrium;
  double t0 = 0.0;    ///< [s] the operating point's time (a tick, its events pending)
  double span = 0.0;  ///< [s] the fewest ticks after which every sampled block is at the same
                      ///< phase again (1 tick when the world's periods divide the controller's), or
                      ///< one period of the intention
  long ticks = 1;     ///< controller ticks in the span
  analysis::TickMapLinearization map;
  analysis::ModalAnalysis modes;
  double fixed_point_distance = 0.0;
  bool at_fixed_point = false;
  std::vector<std::string> notes;  ///< what was chosen or found worth saying, one line each

  bool stable() const { return modes.transversal_radius < 1.0; }

  LoopLinearization() = default;
  LoopLinearization(LoopLinearization&&) = default;
  LoopLinearization& operator=(LoopLinearization&&) = default;
};

/// Linearises `rig`'s loop of `config` (validated here; a deterministic loop only: sensor noise
/// must be 0). The operating point is found by running the loop for settle_time with rk4
/// (fixed step: an error-controlled integrator's map is not smooth in the state) — or, when
/// `operating_state` is given (a previous linearisation's map.x0, same state layout), taken as
/// it is at the same time, so that an unstable config can be linearised about the equilibrium of
/// a stable one (the bisection does so; an equilibrium of the paper's loop does not depend on
/// gains, periods or the shaper). Throws UsageError for a config it cannot linearise (invalid,
/// noisy, too many states, a period that is not a whole number of ticks, a state layout that
/// differs from operating_state's) and std::runtime_error when the run to the operating point
/// fails (the loop diverged there).
LoopLinearization LinearizeLoop(const RigDefinition& rig, const diagrams::RigConfig& config,
                                const LinearizationOptions& options = {},
                                const Eigen::VectorXd* operating_state = nullptr);

/// Every refusal of LinearizeLoop that needs no run, without running: the config invalid, sensor
/// noise, bad options, a period that is not a whole number of ticks, more dynamic states than
/// options.max_states (the loop is built to count them). Throws UsageError.
void CheckLinearizable(const RigDefinition& rig, const diagrams::RigConfig& config,
                       const LinearizationOptions& options = {});

/// "equilibrium", "periodic-orbit", "auto"; ParseOperatingPointKind throws UsageError.
std::string OperatingPointName(OperatingPointKind kind);
OperatingPointKind ParseOperatingPointKind(const std::string& text);

/// The linearisation as JSON: operating point (kind, t0, span, ticks, fixed-point distance),
/// spectral and transversal radius, the `max_modes` largest modes (eigenvalue re/im, |λ|,
/// neutral, dominant states with shares), the finite-difference check, notes; with_matrix adds
/// the Jacobian (row-major) and the state names.
nlohmann::json LinearizationJson(const LoopLinearization& linearization, int max_modes = 12,
                                 bool with_matrix = false);

}  // namespace forcesync::study
