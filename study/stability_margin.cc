#include "study/stability_margin.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "analysis/json_summary.h"
#include "diagrams/command_latency_file.h"
#include "study/rig_definition.h"
#include "study/run_output.h"
#include "study/sweep_row.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

namespace fs = std::filesystem;

constexpr double kGainFactor = 100.0;  // the law's gain and impedance.c_d: [v/100, 100 v]
constexpr double kPeriodFactor = 5.0;  // controller.period: [v/5, 5 v]
constexpr double kTolerance = 0.05;    // the final bracket, relative
constexpr int kShrinks = 8;            // a refused bracket end moved halfway towards v

// The nearest-rank quantile q of the sorted `v`.
double Quantile(const std::vector<double>& v, double q) {
  const size_t n = v.size();
  const size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(n)));
  return v[std::min(n - 1, rank > 0 ? rank - 1 : 0)];
}

double KeyNumber(const diagrams::RigConfig& config, const std::string& key) {
  for (const config::KeyInfo& k : config.KeyInfos())
    if (k.key == key) return k.number;
  return ParameterMargin::kNaN;
}

// One side of a parameter: [end, value] or [value, end], the end moved towards the value while
// the config refuses it. Returns the search (key empty when there was no room).
BoundarySearchResult SearchSide(const RigDefinition& rig, const diagrams::RigConfig& base,
                                const LinearizationOptions& linearization, const MarginKey& k,
                                double value, double end, bool below,
                                const Eigen::VectorXd* reference, MarginKey* used,
                                std::string* note) {
  for (int attempt = 0; attempt <= kShrinks; ++attempt) {
    if (!(below ? end < value : end > value)) break;
    BoundarySearchOptions o;
    o.key = k.key;
    o.low = below ? end : value;
    o.high = below ? value : end;
    o.log = k.log;
    o.relative_tolerance = kTolerance;
    o.own_operating_point = base.ModifiedLaws();  // a robust variant moves the equilibria
    o.settle_off_fixed_point = false;             // one run per search, not one per value
    try {
      CheckBoundarySearch(rig, base, linearization, o);
    } catch (const UsageError&) {
      end = k.log ? std::sqrt(end * value) : 0.5 * (end + value);
      continue;
    }
    (below ? used->low : used->high) = end;
    try {
      return FindStabilityBoundary(rig, base, linearization, o, reference);
    } catch (const std::exception& e) {
      *note += std::string(*note == "" ? "" : "; ") + (below ? "below: " : "above: ") + e.what();
      break;
    }
  }
  (below ? used->low : used->high) = value;
  return {};
}

std::string Side(const BoundarySearchResult& r, double value, const MarginKey& k, bool below) {
  const double lo = below ? k.low : value, hi = below ? value : k.high;
  if (r.key.empty()) return "no room in the bracket";
  if (!r.found)
    return Printf("no boundary in [%g, %g] (%s across)", lo, hi,
                  r.note.find("unstable at both") != std::string::npos ? "unstable" : "stable");
  std::string s = Printf("boundary %g", r.boundary);
  if (value != 0 && std::isfinite(value))
    s += Printf(" (x%.3g, %+.1f %%)", r.boundary / value, 100.0 * (r.boundary - value) / value);
  else
    s += Printf(" (%+g from the value)", r.boundary - value);
  return s + (r.stable_below ? ", stable below it" : ", stable above it");
}

nlohmann::json SideJson(const BoundarySearchResult& r, double value) {
  if (r.key.empty()) return nullptr;
  nlohmann::json j = BoundarySearchJson(r);
  if (r.found) {
    j["distance"] = r.boundary - value;
    j["ratio"] = value != 0 ? analysis::FiniteJson(r.boundary / value) : nullptr;
  }
  return j;
}

}  // namespace

double ParameterMargin::Nearest() const {
  double best = kNaN;
  for (const BoundarySearchResult* r : {&below, &above})
    if (r->found && !(std::abs(r->boundary - value) >= std::abs(best - value))) best = r->boundary;
  return best;
}

std::string StabilityMargin::Refusal() const {
  std::string s = "the configuration is predicted unstable";
  const char* at = timing == "measured" ? "the measured command latency" : "the rig file's timing";
  if (!diverged.empty() && std::isnan(reference_radius))
    return s + ": the model's run to its operating point diverged (" + diverged + ")";
  if (transversal_radius >= 1.0 || std::isnan(reference_radius))
    s += Printf(" (transversal spectral radius %.6g >= 1 of the linearised tick map at %s)",
                transversal_radius, at);
  else
    s += Printf(
        " (transversal spectral radius %.6g >= 1 of the linearised tick map at %s, about "
        "the equilibrium the same loop reaches with %s; about the end of its own run, "
        "%.3g from a fixed point: %.6g)",
        reference_radius, at, reference.c_str(), fixed_point_distance, transversal_radius);
  for (const ParameterMargin& p : parameters) {
    const double b = p.Nearest();
    if (std::isnan(b)) continue;
    const BoundarySearchResult& side = p.below.found && p.below.boundary == b ? p.below : p.above;
    return s + Printf(": %s = %g is %s its predicted boundary %g (stable %s it)",
                      p.swept.key.c_str(), p.value, side.stable_below ? "above" : "below", b,
                      side.stable_below ? "below" : "above");
  }
  std::string keys;
  for (const ParameterMargin& p : parameters) keys += (keys.empty() ? "" : ", ") + p.swept.key;
  return s + ": no swept parameter (" + keys + ") reaches a stable value within its bracket";
}

MeasuredLatency ReadMeasuredLatency(const std::string& path, const std::string& flag) {
  fs::path file = path;
  std::error_code ec;
  if (fs::is_directory(file, ec)) file /= "latency.csv";
  std::vector<double> l;
  try {
    l = diagrams::ReadCommandLatencies(flag, file.string());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  std::sort(l.begin(), l.end());
  MeasuredLatency m;
  m.file = file.string();
  m.flag = flag;
  m.ticks = static_cast<long>(l.size());
  m.p50 = Quantile(l, 0.5);
  m.p99 = Quantile(l, 0.99);
  return m;
}

namespace {
// The finite differences with h and 4h of a column that jumps (∝ 1/h) disagree by 3/4; a smooth
// column's disagree by O(h). Above this, the column is a jump.
constexpr double kJumpDisagreement = 0.5;
}  // namespace

StabilityMargin PredictStabilityMargin(const RigDefinition& rig,
                                       const diagrams::RigConfig& controller,
                                       const MeasuredLatency* measured) {
  const auto start = std::chrono::steady_clock::now();
  StabilityMargin m;
  const RigHardware* hardware = rig.hardware();
  std::optional<double> latency;
  std::string latency_flag = "--latency-from";
  if (measured != nullptr) {
    m.timing = "measured";
    m.latency_file = measured->file;
    m.latency_ticks = measured->ticks;
    m.latency_p50 = measured->p50;
    m.latency_p99 = measured->p99;
    latency = measured->p99;
    latency_flag = measured->flag;
  }
  std::unique_ptr<diagrams::RigConfig> c = controller.Clone();
  diagrams::LoopSettings& loop = c->loop;
  if (loop.scenario != diagrams::Scenario::kPointToPoint || !loop.intention_csv.empty()) {
    m.notes.push_back("run.scenario = " + std::string(diagrams::ToString(loop.scenario)) +
                      (loop.intention_csv.empty() ? "" : " (a recorded intention)") +
                      ": the prediction is of the equilibrium at rest after the point-to-point "
                      "move, with the same laws, gains and timing");
    loop.scenario = diagrams::Scenario::kPointToPoint;
    loop.intention_csv.clear();
  }
  if (loop.duration != 0) {
    m.notes.push_back(
        Printf("run.duration = %g s: the model settles over the scenario's "
               "duration instead",
               loop.duration));
    loop.duration = 0;
  }
  if (loop.sensor.noise_stddev != 0) {
    m.notes.push_back("sensor.noise left out: the linearised map is the deterministic loop's");
    loop.sensor.noise_stddev = 0;
  }
  if (hardware != nullptr)
    for (std::string& note : hardware->SetModelTiming(c.get(), latency, latency_flag))
      m.notes.push_back(std::move(note));

  LinearizationOptions linearization;
  const auto done = [&] {
    m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return m;
  };
  try {
    CheckLinearizable(rig, *c, linearization);
  } catch (const UsageError& e) {
    m.not_predicted = e.what();
    return done();
  }
  m.predicted = true;
  std::vector<MarginKey> keys;
  const std::string gain = c->law().gamma_key;
  const auto around = [&](const std::string& key, double factor) {
    const double v = KeyNumber(*c, key);
    if (v > 0) keys.push_back({key, v / factor, v * factor, true});
  };
  if (!gain.empty()) around(gain, kGainFactor);
  around("controller.period", kPeriodFactor);
  around("impedance.c_d", kGainFactor);
  if (hardware != nullptr)
    for (const MarginKey& k : hardware->MarginKeys(*c)) keys.push_back(k);

  // The searches start from the configured loop's own point (each of them would run it again),
  // or from the equilibrium below.
  std::optional<Eigen::VectorXd> reference;
  try {
    const LoopLinearization own = LinearizeLoop(rig, *c, linearization);
    // A map that jumps at the operating point (a column of the finite differences growing as
    // 1/h: with h and 4h they disagree by 3/4 — a sgn term of the laws switching at f = 0) has
    // no derivative there; an instability its linearisation shows comes through the jump and
    // says nothing about the loop (the arm's network law at rest: radius 407, its run settles).
    const Eigen::VectorXd& rough = own.map.column_disagreement;
    Eigen::Index jump = 0;
    if (!own.stable() && rough.size() > 0 && rough.maxCoeff(&jump) > kJumpDisagreement) {
      m.predicted = false;
      m.not_predicted = Printf(
          "the tick map jumps at the equilibrium (the finite differences with h and 4h disagree "
          "by %.2f in the column of %s: a sgn term switching at rest), where its linearisation "
          "(transversal radius %.3g) cannot judge the loop; robust.boundary_layer > 0 makes the "
          "laws smooth there",
          rough[jump], own.map.names[static_cast<size_t>(jump)].c_str(),
          own.modes.transversal_radius);
      return done();
    }
    reference = own.map.x0;
    m.stable = own.stable();
    m.transversal_radius = own.modes.transversal_radius;
    m.fixed_point_distance = own.fixed_point_distance;
    m.at_fixed_point = own.at_fixed_point;
  } catch (const std::runtime_error& e) {
    m.stable = false;
    m.diverged = e.what();
  }
  // An unstable loop's run may end on a limit cycle (the drive at its current limit), where the
  // map is flat and its linearisation looks stable. The paper's loop has the same equilibrium
  // whatever its gains, periods and damping: the loop is linearised about the equilibrium of the
  // same config with the swept keys at the rig's defaults too, and the searches start from there
  // (not with a robust variant, whose equilibria move with the gains).
  if (!c->ModifiedLaws()) {
    const std::unique_ptr<diagrams::RigConfig> defaults = c->Defaults();
    std::unique_ptr<diagrams::RigConfig> r = c->Clone();
    std::string changed;
    for (const MarginKey& k : keys) {
      const double d = KeyNumber(*defaults, k.key), v = KeyNumber(*c, k.key);
      if (!std::isfinite(d) || d == v) continue;
      try {
        r->SetValue(k.key, NumberText(d));
        changed += (changed.empty() ? "" : ", ") + k.key + Printf(" = %g", d);
      } catch (const std::exception&) {
        // a default the rest of this config does not allow: that key stays
      }
    }
    if (!changed.empty()) {
      try {
        r->Validate();
        const LoopLinearization at_rest = LinearizeLoop(rig, *r, linearization);
        if (at_rest.stable() && at_rest.at_fixed_point) {
          const LoopLinearization about = LinearizeLoop(rig, *c, linearization, &at_rest.map.x0);
          reference = at_rest.map.x0;
          m.reference = changed;
          m.reference_radius = about.modes.transversal_radius;
          if (!about.stable()) m.stable = false;
        }
      } catch (const std::exception&) {
        // the reference cannot be run or does not settle: the own point's verdict stands
      }
    }
  }
  if (!reference) return done();
  for (const MarginKey& k : keys) {
    ParameterMargin p;
    p.swept = k;
    p.value = KeyNumber(*c, k.key);
    const Eigen::VectorXd* at = reference ? &*reference : nullptr;
    p.below = SearchSide(rig, *c, linearization, k, p.value, k.low, true, at, &p.swept, &p.note);
    p.above = SearchSide(rig, *c, linearization, k, p.value, k.high, false, at, &p.swept, &p.note);
    m.parameters.push_back(std::move(p));
  }
  return done();
}

nlohmann::json StabilityMarginJson(const StabilityMargin& m) {
  using analysis::FiniteJson;
  nlohmann::json j;
  j["predicted"] = m.predicted;
  if (!m.predicted) {
    j["not_predicted"] = m.not_predicted;
    j["notes"] = m.notes;
    return j;
  }
  j["what"] =
      "the rig's simulated loop from this run's controller and world keys, linearised about its "
      "equilibrium at rest after the point-to-point move; stable = transversal spectral radius "
      "of the tick map < 1; each swept parameter's boundary searched on both sides of its value";
  j["timing"] = m.timing;
  if (!m.latency_file.empty())
    j["measured_latency"] = {{"file", m.latency_file},
                             {"ticks", m.latency_ticks},
                             {"p50", FiniteJson(m.latency_p50)},
                             {"p99", FiniteJson(m.latency_p99)},
                             {"used", "p99"},
                             {"unit", "s"}};
  j["stable"] = m.stable;
  j["transversal_radius"] = FiniteJson(m.transversal_radius);
  j["fixed_point_distance"] = FiniteJson(m.fixed_point_distance);
  j["at_fixed_point"] = m.at_fixed_point;
  if (!m.diverged.empty()) j["diverged"] = m.diverged;
  if (!m.reference.empty())
    j["reference"] = {{"keys", m.reference},
                      {"transversal_radius", FiniteJson(m.reference_radius)},
                      {"what",
                       "the loop linearised about the equilibrium the same config reaches with "
                       "these keys at the rig's defaults; the boundary searches start from it"}};
  nlohmann::json parameters = nlohmann::json::array();
  for (const ParameterMargin& p : m.parameters)
    parameters.push_back({{"key", p.swept.key},
                          {"value", FiniteJson(p.value)},
                          {"bracket", {p.swept.low, p.swept.high}},
                          {"scale", p.swept.log ? "log" : "linear"},
                          {"below", SideJson(p.below, p.value)},
                          {"above", SideJson(p.above, p.value)},
                          {"nearest_boundary", FiniteJson(p.Nearest())},
                          {"note", p.note}});
  j["parameters"] = parameters;
  j["refused"] = m.Refuses();
  if (m.Refuses()) j["refusal"] = m.Refusal();
  j["notes"] = m.notes;
  j["seconds"] = m.seconds;
  return j;
}

std::vector<std::string> StabilityMarginLines(const StabilityMargin& m) {
  std::vector<std::string> lines;
  if (!m.predicted) {
    lines.push_back("predicted stability margin: not predicted: " + m.not_predicted);
    return lines;
  }
  std::string timing = "the rig file's timing";
  if (!m.latency_file.empty())
    timing = Printf("the measured command latency of %s (p99 %g s, median %g s, %ld ticks)",
                    m.latency_file.c_str(), m.latency_p99, m.latency_p50, m.latency_ticks);
  if (!m.diverged.empty())
    lines.push_back("predicted stability margin at " + timing +
                    ": UNSTABLE, the model's run to its operating point diverged: " + m.diverged);
  else
    lines.push_back(
        Printf("predicted stability margin at %s: %s, transversal spectral radius "
               "%.6f of the linearised tick map (%.2g s)",
               timing.c_str(), m.stable ? "stable" : "UNSTABLE", m.transversal_radius, m.seconds));
  if (!m.reference.empty())
    lines.push_back(
        Printf("  about the equilibrium the same loop reaches with %s: transversal "
               "spectral radius %.6f",
               m.reference.c_str(), m.reference_radius));
  for (const ParameterMargin& p : m.parameters)
    lines.push_back(Printf("  %s = %g: below: ", p.swept.key.c_str(), p.value) +
                    Side(p.below, p.value, p.swept, true) +
                    "; above: " + Side(p.above, p.value, p.swept, false) +
                    (p.note.empty() ? "" : " (" + p.note + ")"));
  if (!m.at_fixed_point)
    lines.push_back(
        Printf("  note: the operating point is %.3g from a fixed point of the map "
               "(the model's run had not settled): a boundary near it may be the "
               "settling's",
               m.fixed_point_distance));
  for (const std::string& note : m.notes) lines.push_back("  note: " + note);
  return lines;
}

}  // namespace forcesync::study
