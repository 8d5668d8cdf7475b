#pragma once

#include <string>

#include "config/key_table.h"
#include "diagrams/rig_config.h"

/// The keys of LoopSettings — what every rig shares — declared once, in groups a rig puts in its
/// table in the order it lists them. Help texts and ranges carry the rig's units
/// (InteractionUnits); defaults are the values the rig's config starts with.
namespace forcesync::diagrams::loop_keys {

using Table = config::KeyTable<RigConfig>;
using Entry = config::KeyEntry<RigConfig>;

/// run.scenario, run.controller (impedance or a registered law), run.duration (with the rig's
/// words for its default lengths, `duration_help`), controller.period, log.period, plots.renderer.
void AddRunKeys(Table* table, const std::string& duration_help);
/// human.c_h, human.k_h, human.k1, human.k2 of the limb (13), human.adaptation_rate.
void AddHumanKeys(Table* table, const InteractionUnits& units);
/// intention.csv: a recorded intention replacing the scenario's curve.
void AddIntentionCsvKey(Table* table, const InteractionUnits& units);
/// sensor.bias, sensor.noise, sensor.seed, sensor.delay of the world's sensor model; `what` is
/// "force" or "torque".
void AddSensorKeys(Table* table, const InteractionUnits& units, const std::string& what);
/// impedance.m_d, impedance.c_d, impedance.g_d of (10)/(12).
void AddImpedanceKeys(Table* table, const InteractionUnits& units);
/// The keys of every registered intention law (used by that law; their {force}, {position},
/// {velocity} in the rig's units), estimator.c_h_law and the estimators' robust.* variants (used
/// by every law with an estimator), and the deprecated estimator.gamma (sets adaptive.gamma,
/// learning.gamma and nn.gamma).
void AddLawKeys(Table* table, const InteractionUnits& units);
/// shaper.omega.
void AddShaperKey(Table* table);
/// integrator.method and integrator.rtol, atol, max_step, fixed_step, initial_step (each in effect
/// for the error-controlled methods or for rk4).
void AddIntegratorKeys(Table* table);
/// monitor.lyapunov, monitor.stop, monitor.tolerance, monitor.state_bound, monitor.converged_rms.
void AddMonitorKeys(Table* table, const InteractionUnits& units);
/// metrics.threshold: the force below which the metrics' "time below" counts.
void AddMetricsKeys(Table* table, const InteractionUnits& units);

/// "adaptive, learning, nn": the registered laws that have an estimator (the "used by" of keys
/// every estimator reads).
std::string EstimatorLawNames();
/// Whether `config` runs a law with an estimator block.
bool HasEstimator(const RigConfig& config);
/// `text` with {force}, {position}, {velocity} replaced by the rig's units.
std::string WithUnits(std::string text, const InteractionUnits& units);

}  // namespace forcesync::diagrams::loop_keys
