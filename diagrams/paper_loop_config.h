#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/plot_renderer.h"
#include "diagrams/estimator_factory.h"
#include "diagrams/force_sensor_chain.h"
#include "diagrams/intention_source.h"
#include "diagrams/stability_settings.h"
#include "diagrams/study_cases.h"
#include "plants/two_link_arm_plant.h"
#include "systems/simulation/integrator.h"

namespace forcesync::diagrams {

/// How the arm controller turns the shaped Cartesian reference into the joint reference.
enum class InverseKinematicsKind {
  kClosedForm,  ///< control::InverseKinematics: q_d = φ⁻¹(X_r) (the recipe)
  kIntegrated,  ///< control::IntegratedInverseKinematics: q_d = ∫ J⁻¹(q) Ẋ_r dt (Section 4)
};

/// Everything that defines one closed-loop run of the paper's study. Defaults are the paper's
/// Section 5.1 values and the discrete-time recipe of docs/controller_recipe.md (controller sampled
/// at 1 kHz). Units SI. Validate() refuses every out-of-range value naming the key (the dotted name
/// used by SetValue and the CLI), the value and the allowed range.
struct PaperLoopConfig {
  /// The most samples the learning law's memory (one period, T/dt) may hold.
  static constexpr double kMaxLearningSamples = 1e6;
  /// How far [rad] the start elbow angle must stay from the singular poses q2 = 0 and q2 = π.
  static constexpr double kStartPoseSingularityMargin = 0.01;

  Scenario scenario = Scenario::kPointToPoint;
  Controller controller = Controller::kAdaptive;
  double duration = 0.0;  ///< run.duration [s]: 0 (the scenario's: 15, 20 s, 2π/ω) or [1e-6, 1e6]
  double controller_period = 1e-3;  ///< controller.period dt [s] of every controller block
  double log_period = 1e-3;         ///< log.period [s] between trajectory rows, > 0

  plants::TwoLinkArmPlantConfig arm;  ///< arm parameters, backend (Simbody default), start pose

  // Human limb (13): f = c_h ẋ + k_h (x − x_h) − (k1 x − k2 ẋ)/(1 + x² + ẋ²).
  double c_h = 1.0;   ///< [N s/m] ≥ 0
  double k_h = 50.0;  ///< [N/m] > 0
  double k1 = 0.4;    ///< [N/m] ≥ 0
  double k2 = 0.1;    ///< [N s/m] ≥ 0

  // Intention x_h(t).
  double target = 0.25;                         ///< point-to-point x_h [m]
  double mean = 0.2;                            ///< periodic/arbitrary centre [m]
  double amplitude = 0.1;                       ///< periodic/arbitrary amplitude [m]
  double omega = 3.14159265358979323846 / 2.0;  ///< periodic/arbitrary ω [rad/s] > 0
  /// A recorded intention (CSV "t,x_h", linearly interpolated) that replaces the scenario's curve
  /// (plants::CsvIntentionSource); "" = none.
  std::string intention_csv;

  /// plots.renderer: what draws the PNG figures of the run (the CSV and the results do not depend
  /// on it): in process (default) or gnuplot.
  analysis::PlotRenderer plots_renderer = analysis::PlotRenderer::kBuiltin;

  /// The world's force sensor (ideal by default).
  SensorSettings sensor;

  // Impedance model (10)/(12), per direction.
  double m_d = 1.5;    ///< [kg] > 0 (not given by the paper; recipe §4 stage 1)
  double c_d = 150.0;  ///< [N s/m] > 0
  double g_d = 0.0;    ///< [N/m] ≥ 0 (the baseline needs 0)

  // Intention estimators.
  double gamma = 0.01;           ///< γ of (18), (20), (21), > 0
  double learning_period = 0.0;  ///< T of (20) [s]; 0 = 2π/ω (4 s); a whole number of dt
  control::LearningSeed learning_seed = control::LearningSeed::kImpedance;
  control::RbfNetwork network = control::RbfNetwork::Recipe();  ///< law (21)
  double nn_width = 2.0;  ///< η of every Gaussian (normalised units) > 0; overrides network.widths
  /// If set, replaces the built-in estimator of the adaptive/learning/nn controllers (the
  /// controller then only names the run). Not settable by key; for C++ users (see
  /// examples/custom_estimator.cc).
  EstimatorFactory estimator_factory;

  double shaper_omega = 25.0;  ///< reference shaper natural frequency [rad/s] > 0
  InverseKinematicsKind ik_kind = InverseKinematicsKind::kClosedForm;

  // Inner loop (6)-(8).
  double alpha = 1.0;                                      ///< [1/s] > 0
  Eigen::Vector2d K = Eigen::Vector2d(5, 7.5);             ///< [N m s/rad] > 0
  Eigen::Vector3d Gamma = Eigen::Vector3d::Constant(0.5);  ///< ≥ 0

  // Integration.
  systems::IntegratorKind integrator = systems::IntegratorKind::kCvodeAdams;
  systems::IntegratorSettings settings = DefaultIntegratorSettings();

  /// The laws' variants (c_h law, robust variants), the Lyapunov monitors and a human who adapts
  /// (docs/stability_analysis.md); defaults: the paper's loop, monitors off.
  StabilitySettings stability;

  /// rtol 1e-4, atol 1e-6, first step after each event 1e-3 s (one controller tick; smaller
  /// controller periods shorten it automatically: CVODE never steps past the next event), rk4
  /// step 1e-4 s.
  static systems::IntegratorSettings DefaultIntegratorSettings();

  /// The duration in effect (the scenario's default when `duration` is 0).
  double EffectiveDuration() const;
  /// The learning period in effect (2π/ω when `learning_period` is 0).
  double EffectiveLearningPeriod() const;
  /// The intention x_h(t) of the scenario (or the recorded one).
  diagrams::IntentionSpec Intention() const;

  /// Refuses the config unless it can run: every key in its range (the key table's), the
  /// whole-config checks — the start pose non-singular and the pose the controller's IK returns
  /// for its own tip position, the learning period a whole number of ticks, a period of the
  /// intention and within kMaxLearningSamples — and the arm's and the integrator's own checks.
  /// std::invalid_argument "<key> = <value> is out of range; allowed: …".
  void Validate() const;
  /// The start-pose part of Validate().
  void ValidateStartPose() const;

  /// Sets one value by its dotted key, e.g. "human.k_h" = "60", "run.controller" = "nn", and
  /// returns the key's canonical name: `key`, or the new name of a deprecated spelling
  /// ("controller_period" → "controller.period"; config_keys::RenamedKeys()), which the caller
  /// should report (config_keys::DeprecationMessage). Throws std::invalid_argument naming the key
  /// and, for an unknown key, listing the known ones; for a bad value, saying what is allowed. The
  /// config is unchanged on error.
  std::string SetValue(std::string_view key, std::string_view value);
  /// Whether `key` (any spelling) is read by this config's run: its controller uses it and its
  /// condition holds (e.g. integrator.fixed_step only with rk4). False for an unknown key.
  bool KeyInEffect(std::string_view key) const;
  /// Every key SetValue accepts, with its current value as text, its meaning, its allowed values
  /// and who uses it ("all", "learning", "nn; sensor.noise > 0").
  struct KeyInfo {
    std::string key;
    std::string value;
    std::string help;
    std::string allowed;
    std::string used_by;
  };
  std::vector<KeyInfo> Keys() const;
};

}  // namespace forcesync::diagrams
