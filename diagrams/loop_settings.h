#pragma once

#include <string>

#include "analysis/plot_renderer.h"
#include "control/intention_law_options.h"
#include "control/law_parameters.h"
#include "diagrams/force_sensor_chain.h"
#include "diagrams/monitor_settings.h"
#include "diagrams/scenario.h"
#include "systems/simulation/integrator.h"

namespace forcesync::diagrams {

/// The units of a rig's interaction space, for the help texts and ranges of the keys every rig
/// shares: the arm's Cartesian axis (N, m, m/s) or a joint (N m, rad, rad/s).
struct InteractionUnits {
  std::string force = "N";
  std::string position = "m";
  std::string velocity = "m/s";
  /// The impedance model's and the limb's derived units.
  std::string mass = "kg";              ///< m_d
  std::string damping = "N s/m";        ///< c_d, c_h, k2
  std::string stiffness = "N/m";        ///< g_d, k_h, k1
  static InteractionUnits Cartesian();  ///< N, m, m/s, kg, N s/m, N/m
  static InteractionUnits Joint();      ///< N m, rad, rad/s, N m s^2/rad, N m s/rad, N m/rad
};

/// The human limb (13), f = c_h ẋ + k_h (x − x_h) − (k1 x − k2 ẋ)/(1 + x² + ẋ²), in the rig's
/// interaction units (human.*), and a human who adapts.
struct HumanSettings {
  double c_h = 1.0;   ///< [N s/m] ≥ 0
  double k_h = 50.0;  ///< [N/m] > 0
  double k1 = 0.4;    ///< [N/m] ≥ 0
  double k2 = 0.1;    ///< [N s/m] ≥ 0
  /// plants::AdaptingIntention: x_h moves towards the robot at this rate [1/s] ≥ 0 on top of the
  /// scenario's intention (human.adaptation_rate; 0 = the paper's fixed intention).
  double adaptation_rate = 0.0;
};

/// What every rig's loop has, in the rig's interaction space (x along the axis the human acts on,
/// f the interaction force or torque): the run, the human limb (13), the recorded intention, the
/// sensor model, the impedance model (10)/(12), the intention law and its keys' values, the ĉ_h
/// sign and robust variants of the laws, the reference shaper, the integration, the Lyapunov
/// monitors and the metrics' threshold. Declared once: every rig's key table lists these keys
/// (diagrams/loop_keys.h), with the rig's units and defaults. Units SI.
struct LoopSettings {
  Scenario scenario = Scenario::kPointToPoint;
  /// run.controller: "impedance" or the name of a registered intention law
  /// (control::IntentionLawRegistry).
  std::string law = "adaptive";
  double duration = 0.0;            ///< run.duration [s]; 0 = the scenario's (the rig says)
  double controller_period = 1e-3;  ///< controller.period dt [s] of every controller block
  double log_period = 1e-3;         ///< log.period [s] between trajectory rows, > 0
  /// plots.renderer: what draws the PNG figures (results do not depend on it).
  analysis::PlotRenderer plots_renderer = analysis::PlotRenderer::kBuiltin;

  HumanSettings human;
  /// A recorded intention (CSV "t,x_h", linearly interpolated) that replaces the scenario's curve;
  /// "" = none.
  std::string intention_csv;
  SensorSettings sensor;  ///< the world's force/torque sensor (ideal by default)

  double m_d = 1.5, c_d = 150.0, g_d = 0.0;  ///< impedance model (10)/(12)

  control::LawParameters laws;               ///< the values of the laws' keys (adaptive.gamma, …)
  control::IntentionLawOptions law_options;  ///< estimator.c_h_law, robust.* of the estimators

  double shaper_omega = 25.0;  ///< reference shaper natural frequency [rad/s] > 0

  systems::IntegratorKind integrator = systems::IntegratorKind::kCvodeAdams;
  systems::IntegratorSettings settings;

  MonitorSettings monitors;
  /// [force unit] > 0: the metrics' "time below" threshold (the paper's 0.1 N for the arm).
  double metrics_threshold = 0.1;
};

}  // namespace forcesync::diagrams
