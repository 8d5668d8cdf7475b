#pragma once

#include <Eigen/Core>

#include "control/intention_law.h"
#include "systems/framework/output_port.h"

namespace forcesync::systems {
class DiagramBuilder;
}  // namespace forcesync::systems

namespace forcesync::diagrams {

class RigConfig;

/// The settings of the outer loop, per rig (the arm's Cartesian axis or a joint).
struct OuterLoopSettings {
  double m_d = 1.5, c_d = 150.0, g_d = 0.0;  ///< impedance model (10)/(12), SI of the rig's axis
  double period = 1e-3;                      ///< controller period dt [s]
  double x_start = 0.2;                      ///< the start position [m or rad]
  int axis = 0;                              ///< the arm's axis the human acts along (arm only)
  double other_axis_value = 0.0;             ///< the command on the other axis (arm only) [m]
  /// φ [N] of the rest position's sat(f/φ) in (16) (control::RestPosition); 0 = the paper's sgn.
  double boundary_layer = 0.0;
  /// The law that moves the rest position and what it is built from; a law without an estimator
  /// (or null): the impedance (damping) baseline, x0 = x_start.
  const control::IntentionLaw* law = nullptr;
  control::LawContext law_context;
};

/// The outer loop of `config`: its impedance model, period, start, law and the law's variants
/// (the arm sets `axis` and `other_axis_value` itself). The law context points into `config`,
/// which must outlive the building.
OuterLoopSettings OuterLoopSettingsOf(const RigConfig& config);

/// The ports of the outer loop, for the stages after it and for logging.
struct OuterLoopPorts {
  systems::OutputPort<double> f_filtered;    ///< f' of (12)
  systems::OutputPort<double> x0;            ///< rest position (15) (or x_start)
  systems::OutputPort<double> x_d;           ///< x_d = x0 − f' (11)
  systems::OutputPort<Eigen::Vector2d> X_d;  ///< x_d on `axis`, other_axis_value on the other
  systems::OutputPort<control::IntentionEstimate> estimate;  ///< invalid for the baseline
};

/// Adds the outer loop of the paper to `builder`, between the sampled measurements f, x, ẋ and
/// the position command:
///
///   f ─┬─▶ ImpedanceFilter (12) "impedance_filter" ─f'─┬──────────────────────────┐
///      └─▶ estimator (the law) ─────────── estimate ───┴─▶ RestPosition (15)-(16) ─▶ x0, x_d, X_d
///   x, ẋ ──▶ estimator, RestPosition                       "rest_position"
///
/// or, for the baseline (no estimator), FixedRestPosition "rest_position" (x0 = x_start,
/// x_d = x_start − f'). Each law brings its own wiring: its build function says which inputs its
/// block has and only those are connected. Throws std::invalid_argument if a law returns no
/// estimate port.
OuterLoopPorts AddOuterLoop(systems::DiagramBuilder& builder, const OuterLoopSettings& settings,
                            const systems::OutputPort<double>& f,
                            const systems::OutputPort<double>& x,
                            const systems::OutputPort<double>& xdot);

/// Exports what every rig's controller exports of its outer loop (diagrams/closed_loop.h,
/// controller_ports): f_filtered, x0, x_d, the estimate (with a law) and the sampled f, x, ẋ the
/// laws read.
void ExportOuterLoopOutputs(systems::DiagramBuilder& builder, const OuterLoopPorts& outer,
                            const systems::OutputPort<double>& f,
                            const systems::OutputPort<double>& x,
                            const systems::OutputPort<double>& xdot);

}  // namespace forcesync::diagrams
