#include "study/loop_linearization.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "config/value_text.h"
#include "study/rig_definition.h"
#include "study/run_output.h"
#include "study/usage_error.h"
#include "systems/framework/diagram.h"
#include "systems/framework/leaf_system.h"
#include "systems/simulation/simulator.h"

namespace forcesync::study {
namespace {

long WholeTicks(double span, double dt, const std::string& what) {
  const double n = span / dt;
  const long k = std::lround(n);
  if (k < 1 || std::abs(n - static_cast<double>(k)) > 1e-9 * std::max(1.0, n))
    throw UsageError(
        what + Printf(" (%g s) is not a whole number of controller periods (%g s)", span, dt));
  return k;
}

void CollectPeriods(const systems::System& s, std::vector<double>* periods) {
  if (const auto* d = dynamic_cast<const systems::Diagram*>(&s)) {
    for (int i = 0; i < d->num_subsystems(); ++i) CollectPeriods(d->subsystem(i), periods);
  } else if (const auto* leaf = dynamic_cast<const systems::LeafSystem*>(&s)) {
    for (const auto& u : leaf->periodic_updates()) periods->push_back(u.period);
  }
}

constexpr long kMaxSpanTicks = 1000;

/// The fewest controller ticks after which every sampled block of the loop (the world's drive
/// regulators too) is back at the same phase: the map over them is the same map at every tick. A
/// controller period of 0.5 ms against a 1 ms drive cycle alternates between two one-tick maps,
/// whose product over 2 ticks is the loop's.
long CommonTicks(const systems::Diagram& diagram, double dt) {
  std::vector<double> periods;
  CollectPeriods(diagram, &periods);
  for (long n = 1; n <= kMaxSpanTicks; ++n) {
    bool whole = true;
    for (double p : periods) {
      const double k = n * dt / p;
      if (std::abs(k - std::round(k)) > 1e-9 * std::max(1.0, k)) {
        whole = false;
        break;
      }
    }
    if (whole) return n;
  }
  std::sort(periods.begin(), periods.end());
  periods.erase(std::unique(periods.begin(), periods.end()), periods.end());
  std::string list;
  for (double p : periods) list += (list.empty() ? "" : ", ") + config::FormatShort(p);
  throw UsageError(
      Printf("the loop's sampled blocks (periods %s s) do not come back to the same "
             "phase within %ld controller periods of %g s: its tick map is not "
             "periodic; choose periods that are whole multiples of each other",
             list.c_str(), kMaxSpanTicks, dt));
}

// Newton estimate of the distance to a fixed point: (J − I) δ = −r, least squares with the
// singular values below `neutral` dropped (moving along a set of equilibria changes nothing).
double FixedPointDistance(const analysis::TickMapLinearization& map, double neutral) {
  const long n = map.x0.size();
  const Eigen::MatrixXd a = map.jacobian - Eigen::MatrixXd::Identity(n, n);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(neutral / std::max(1.0, svd.singularValues().maxCoeff()));
  const Eigen::VectorXd delta = svd.solve(-map.residual);
  double d = 0.0;
  for (long i = 0; i < n; ++i)
    d = std::max(d, std::abs(delta[i]) / std::max(1.0, std::abs(map.x0[i])));
  return d;
}

}  // namespace

std::string OperatingPointName(OperatingPointKind kind) {
  switch (kind) {
    case OperatingPointKind::kAuto:
      return "auto";
    case OperatingPointKind::kEquilibrium:
      return "equilibrium";
    case OperatingPointKind::kPeriodicOrbit:
      return "periodic-orbit";
  }
  return "auto";
}

OperatingPointKind ParseOperatingPointKind(const std::string& text) {
  for (OperatingPointKind k : {OperatingPointKind::kAuto, OperatingPointKind::kEquilibrium,
                               OperatingPointKind::kPeriodicOrbit})
    if (OperatingPointName(k) == text) return k;
  throw UsageError("--about '" + text + "' is unknown; allowed: auto, equilibrium, periodic-orbit");
}

namespace {

/// What LinearizeLoop sets up before it runs anything: the config as linearised, the operating
/// point's kind, span and time, the loop and the simulator's settings, the state count checked.
struct Prepared {
  LoopLinearization out;
  diagrams::ClosedLoop loop;
  systems::SimulatorConfig sim;
  int states = 0;
};

Prepared Prepare(const RigDefinition& rig, const diagrams::RigConfig& given,
                 const LinearizationOptions& options) {
  Prepared p;
  LoopLinearization& out = p.out;
  out.config = given.Clone();
  diagrams::RigConfig& config = *out.config;
  diagrams::LoopSettings& l = config.loop;
  try {
    config.Validate();
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  if (l.sensor.noise_stddev != 0.0)
    throw UsageError(
        Printf("sensor noise (%g %s) makes the loop random: linearisation needs "
               "sensor.noise = 0",
               l.sensor.noise_stddev, config.units().force.c_str()));
  if (const std::string varying = config.VaryingTickMap(); !varying.empty())
    throw UsageError(varying);
  if (!(options.settle_time >= 0) || options.max_states < 1 || !(options.fixed_point_tolerance > 0))
    throw UsageError("linearisation: settle time must be >= 0, max states >= 1, tolerance > 0");
  if (l.integrator != systems::IntegratorKind::kRk4) {
    out.notes.push_back("integrator: rk4 with step " + Printf("%g s", l.settings.fixed_step) +
                        " (the config's " + std::string(systems::IntegratorKindName(l.integrator)) +
                        " is error-controlled: its tick map is not smooth in the state)");
    l.integrator = systems::IntegratorKind::kRk4;
  }
  out.kind = options.kind;
  if (out.kind == OperatingPointKind::kAuto)
    out.kind = l.scenario == diagrams::Scenario::kPointToPoint && l.intention_csv.empty()
                   ? OperatingPointKind::kEquilibrium
                   : OperatingPointKind::kPeriodicOrbit;
  if (out.kind == OperatingPointKind::kEquilibrium &&
      l.scenario != diagrams::Scenario::kPointToPoint)
    out.notes.push_back(
        "an equilibrium of a loop driven by a moving intention is not one: the "
        "fixed-point distance below says how far the point is from one");
  const double dt = l.controller_period;
  if (out.kind == OperatingPointKind::kPeriodicOrbit) {
    out.span = config.IntentionPeriod();
    out.ticks =
        WholeTicks(out.span, dt, "the intention's period, " + config.IntentionPeriodSource());
  }
  const double settle = options.settle_time > 0 ? options.settle_time : config.EffectiveDuration();
  out.t0 = out.kind == OperatingPointKind::kPeriodicOrbit
               ? std::ceil(settle / out.span - 1e-9) * out.span
               : std::round(settle / dt) * dt;

  p.loop = rig.BuildLoop(config);
  if (out.kind == OperatingPointKind::kEquilibrium) {
    out.ticks = CommonTicks(*p.loop.diagram, dt);
    out.span = static_cast<double>(out.ticks) * dt;
  } else if (const long n = CommonTicks(*p.loop.diagram, dt); out.ticks % n != 0) {
    throw UsageError(
        Printf("the intention's period (%g s, %ld ticks) is not a whole number of "
               "the loop's common sampling span (%ld ticks): the monodromy map "
               "would not be periodic",
               out.span, out.ticks, n));
  }
  p.sim.integrator = l.integrator;
  p.sim.settings = l.settings;
  const int n = systems::Simulator(*p.loop.diagram, p.sim).context().num_dynamic_states();
  if (n > options.max_states)
    throw UsageError(
        Printf("the loop has %d dynamic states, over the limit of %d: its "
               "linearisation would take %d runs of %ld ticks and a %d x %d "
               "eigenproblem (the learning law keeps one memory entry per tick of "
               "its period); linearise the point-to-point or NN loops, or raise the "
               "limit (--max-states)",
               n, options.max_states, 4 * n + 1, out.ticks, n, n));
  p.states = n;
  return p;
}

}  // namespace

void CheckLinearizable(const RigDefinition& rig, const diagrams::RigConfig& config,
                       const LinearizationOptions& options) {
  Prepare(rig, config, options);
}

LoopLinearization LinearizeLoop(const RigDefinition& rig, const diagrams::RigConfig& given,
                                const LinearizationOptions& options,
                                const Eigen::VectorXd* operating_state) {
  Prepared p = Prepare(rig, given, options);
  LoopLinearization out = std::move(p.out);
  const diagrams::ClosedLoop& loop = p.loop;
  const systems::SimulatorConfig& sim = p.sim;
  const int n = p.states;
  systems::Simulator simulator(*loop.diagram, sim);
  if (operating_state) {
    if (operating_state->size() != n)
      throw UsageError(Printf("the operating point has %ld states but this config's loop has %d",
                              static_cast<long>(operating_state->size()), n));
    simulator.context().SetTime(out.t0);
    simulator.context().SetDynamicState(*operating_state);
    simulator.Initialize();
  } else {
    const systems::SimulationStatus status = simulator.AdvancePendingTo(out.t0);
    if (!status.ok())
      throw std::runtime_error(Printf("the run to the operating point (t0 = %g s) failed at t = %g "
                                      "s: ",
                                      out.t0, status.time) +
                               status.message);
  }
  out.map = analysis::LinearizeTickMap(*loop.diagram, sim, simulator.context(), out.span,
                                       options.jacobian);
  out.modes = analysis::AnalyzeModes(out.map.jacobian, out.map.names, options.modes);
  out.fixed_point_distance = FixedPointDistance(out.map, options.modes.neutral_tolerance);
  out.at_fixed_point = out.fixed_point_distance <= options.fixed_point_tolerance;
  if (!out.at_fixed_point)
    out.notes.push_back(
        Printf("not at a fixed point of the map: the Newton estimate of the "
               "distance to one is %.3g (tolerance %.3g); the modes are those of "
               "the map along the trajectory there",
               out.fixed_point_distance, options.fixed_point_tolerance));
  if (out.modes.neutral_count > 0)
    out.notes.push_back(
        Printf("%d neutral mode(s) (|lambda - 1| <= %g): directions along a set "
               "of equilibria (estimates no signal excites at rest); left out of "
               "the transversal radius",
               out.modes.neutral_count, options.modes.neutral_tolerance));
  const double rough =
      out.map.column_disagreement.size() ? out.map.column_disagreement.maxCoeff() : 0.0;
  if (rough > 1e-4) {
    Eigen::Index j = 0;
    out.map.column_disagreement.maxCoeff(&j);
    out.notes.push_back(
        Printf("the finite differences with h and 4h disagree by %.3g in the "
               "column of %s: the map is not smooth there (a sgn term switching?)",
               rough, out.map.names[static_cast<size_t>(j)].c_str()));
  }
  return out;
}

nlohmann::json LinearizationJson(const LoopLinearization& l, int max_modes, bool with_matrix) {
  auto finite = [](double v) -> nlohmann::json {
    if (std::isfinite(v)) return v;
    return nullptr;
  };
  nlohmann::json modes = nlohmann::json::array();
  for (size_t k = 0; k < l.modes.modes.size() && static_cast<int>(k) < max_modes; ++k) {
    const analysis::Mode& m = l.modes.modes[k];
    nlohmann::json states = nlohmann::json::array();
    for (const auto& [name, share] : m.dominant_states)
      states.push_back({{"state", name}, {"share", share}});
    modes.push_back({{"re", m.eigenvalue.real()},
                     {"im", m.eigenvalue.imag()},
                     {"magnitude", m.magnitude},
                     {"neutral", m.neutral},
                     {"states", states}});
  }
  nlohmann::json j = {
      {"operating_point",
       {{"kind", OperatingPointName(l.kind)},
        {"t0", l.t0},
        {"span", l.span},
        {"ticks", l.ticks},
        {"fixed_point_distance", finite(l.fixed_point_distance)},
        {"at_fixed_point", l.at_fixed_point},
        {"residual_max_abs", l.map.residual.size() ? l.map.residual.cwiseAbs().maxCoeff() : 0.0}}},
      {"states", l.map.x0.size()},
      {"spectral_radius", l.modes.spectral_radius},
      {"transversal_radius", l.modes.transversal_radius},
      {"neutral_modes", l.modes.neutral_count},
      {"stable", l.stable()},
      {"modes", modes},
      {"finite_differences",
       {{"runs", l.map.simulated_spans},
        {"max_column_disagreement",
         l.map.column_disagreement.size() ? l.map.column_disagreement.maxCoeff() : 0.0}}},
      {"integrator", std::string(systems::IntegratorKindName(l.config->loop.integrator))},
      {"notes", l.notes}};
  if (with_matrix) {
    j["state_names"] = l.map.names;
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index r = 0; r < l.map.jacobian.rows(); ++r) {
      std::vector<double> row(static_cast<size_t>(l.map.jacobian.cols()));
      for (Eigen::Index c = 0; c < l.map.jacobian.cols(); ++c)
        row[static_cast<size_t>(c)] = l.map.jacobian(r, c);
      rows.push_back(row);
    }
    j["jacobian"] = rows;
    j["x0"] = std::vector<double>(l.map.x0.data(), l.map.x0.data() + l.map.x0.size());
  }
  return j;
}

}  // namespace forcesync::study
