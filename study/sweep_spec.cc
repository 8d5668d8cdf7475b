#include "study/sweep_spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <set>

#include "config/renamed_keys.h"
#include "config/value_text.h"
#include "study/run_output.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  /// The rig the file's `rig:` names (or `given`, or the arm), whose keys it may set.
  void ChooseRig(const YAML::Node& root, const std::string& given) {
    std::string name = given.empty() ? "arm" : given;
    if (root.IsMap())
      for (auto it = root.begin(); it != root.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == "rig") {
          rig_line_ = LineOf(it->first);
          const std::string in_file = Scalar(it->second, "rig");
          if (!given.empty() && in_file != given)
            Fail(rig_line_,
                 "rig: '" + in_file + "', but --rig " + given + " (give one, or the same in both)");
          name = in_file;
        }
    try {
      rig_ = &RigRegistry::Global().Get(name);
    } catch (const UsageError& e) {
      Fail(rig_line_ > 0 ? rig_line_ : 1, std::string("rig: ") + e.what());
    }
    keys_ = &rig_->NewConfig()->Keys();
  }

  [[noreturn]] void Fail(int line, const std::string& what) const {
    throw UsageError(file_ + ":" + std::to_string(line) + ": " + what);
  }

  std::string Scalar(const YAML::Node& node, const std::string& where) const {
    if (!node.IsScalar()) Fail(LineOf(node), where + " must be a single value");
    return node.Scalar();
  }

  // The key system's parsers (config/value_text.h), with the file and line in front.
  double Number(const YAML::Node& node, const std::string& where) const {
    const std::string text = Scalar(node, where);
    try {
      return config::ParseFiniteNumber(where, text);
    } catch (const std::invalid_argument& e) {
      Fail(LineOf(node), e.what());
    }
  }

  std::int64_t Count(const YAML::Node& node, const std::string& where, std::int64_t lo,
                     std::int64_t hi) const {
    const std::string text = Scalar(node, where);
    try {
      return config::ParseWhole(where, text, lo, hi);
    } catch (const std::invalid_argument& e) {
      Fail(LineOf(node), e.what());
    }
  }

  std::pair<double, double> Pair(const YAML::Node& node, const std::string& where) const {
    if (!node.IsSequence() || node.size() != 2)
      Fail(LineOf(node), where + " must be a list of two numbers [a, b]");
    return {Number(node[0], where), Number(node[1], where)};
  }

  /// The canonical name of `key` (a deprecated spelling is accepted and reported once in
  /// `warnings_`), or a failure naming the line.
  std::string CheckKey(const std::string& key, int line, const std::string& section) {
    const config::KeyEntry<diagrams::RigConfig>* e = keys_->Find(key);
    if (e == nullptr)
      Fail(line, section + ": unknown config key '" + key + "' of the rig '" +
                     std::string(rig_->name()) + "' (see 'forcesync keys --rig " +
                     std::string(rig_->name()) + "' for the known keys)");
    if (!e->replaced_by.empty())
      warnings_.push_back(file_ + ":" + std::to_string(line) + ": " +
                          config::DeprecationMessage(key, e->replaced_by));
    else if (e->key != key)
      warnings_.push_back(file_ + ":" + std::to_string(line) + ": " +
                          config::DeprecationMessage(key, e->key));
    return e->key;
  }

  void FlattenBase(const YAML::Node& node, const std::string& prefix, int line,
                   std::vector<config::YamlItem>* out) {
    switch (node.Type()) {
      case YAML::NodeType::Map:
        for (auto it = node.begin(); it != node.end(); ++it) {
          const std::string key = Scalar(it->first, "base: a key");
          FlattenBase(it->second, prefix.empty() ? key : prefix + "." + key, LineOf(it->first),
                      out);
        }
        return;
      case YAML::NodeType::Scalar: {
        const std::string key = CheckKey(prefix, line, "base");
        for (const config::YamlItem& item : *out)
          if (item.key == key)
            Fail(line, "base: key '" + prefix + "' is given twice (also on line " +
                           std::to_string(item.line) + ")");
        out->push_back({key, node.Scalar(), line});
        return;
      }
      case YAML::NodeType::Sequence:
        Fail(line, "base: key '" + prefix +
                       "' has a list; base values are single values (sweep a key under grid:)");
      default:
        Fail(line, "base: key '" + prefix + "' has no value");
    }
  }

  SweepAxis Axis(const std::string& key, int line, const YAML::Node& node) const {
    SweepAxis axis;
    axis.key = key;
    axis.line = line;
    const std::string where = "grid: key '" + key + "'";
    if (node.IsSequence()) {
      if (node.size() == 0) Fail(line, where + ": the list of values is empty");
      axis.numeric = true;
      for (const YAML::Node& v : node) {
        const std::string text = Scalar(v, where + ": a value");
        axis.values.push_back(text);
        axis.value_lines.push_back(LineOf(v));
        if (const std::optional<double> d = config::NumberIn(text))
          axis.numbers.push_back(*d);
        else
          axis.numeric = false;
      }
      if (!axis.numeric) axis.numbers.clear();
    } else if (node.IsMap()) {
      const bool lin = static_cast<bool>(node["lin"]), log = static_cast<bool>(node["log"]);
      for (auto it = node.begin(); it != node.end(); ++it) {
        const std::string k = Scalar(it->first, where);
        if (k != "lin" && k != "log" && k != "count")
          Fail(LineOf(it->first), where + ": unknown range field '" + k +
                                      "'; allowed: lin: [a, b] or log: [a, b], and count: n");
      }
      if (lin == log)
        Fail(line, where + ": a range needs exactly one of lin: [a, b] or log: [a, b]");
      if (!node["count"]) Fail(line, where + ": a range needs count: n (the number of values)");
      const auto [a, b] = Pair(node[lin ? "lin" : "log"], where + (lin ? ": lin" : ": log"));
      // One rule: a range runs upwards from low < high over count >= 2 values; one value, or
      // values in another order, are a list.
      const long n = Count(node["count"], where + ": count", 2, 1000000);
      if (log && !(a > 0 && b > 0))
        Fail(line, where + ": log range bounds must be > 0 (got " + Printf("%g, %g", a, b) + ")");
      if (a == b)
        Fail(line, where + ": an empty range (both bounds " + Printf("%g", a) +
                       "); a range needs low < high, one value is a list: [" + Printf("%g", a) +
                       "]");
      if (!(a < b))
        Fail(line, where + ": a range needs low < high (got " + Printf("%g, %g", a, b) +
                       "); values in descending order are a list: [v1, v2, ...]");
      axis.numeric = true;
      axis.log_spaced = log;
      for (long i = 0; i < n; ++i) {
        const double s = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
        double v = lin ? a + (b - a) * s : a * std::pow(b / a, s);
        if (i == n - 1) v = b;
        // 12 significant digits: 0.001 rather than 0.0010000000000000002 from a log range.
        const std::string text = config::FormatNumber(v);
        axis.values.push_back(text);
        axis.value_lines.push_back(line);
        axis.numbers.push_back(*config::NumberIn(text));
      }
    } else {
      Fail(line, where + ": expected a list [v1, v2, ...] or a range {lin: [a, b], count: n}");
    }
    if (axis.numeric)
      for (size_t i = 1; i < axis.numbers.size(); ++i)
        if (axis.numbers[i] == axis.numbers[i - 1])
          Fail(axis.value_lines[i], where + ": the value " + axis.values[i] + " is repeated");
    return axis;
  }

  SweepDistribution Distribution(const std::string& key, int line, const YAML::Node& node) const {
    const std::string where = "monte_carlo: parameter '" + key + "'";
    if (!node.IsMap())
      Fail(line, where +
                     ": expected {uniform: [lo, hi]}, {log_uniform: [lo, hi]} or "
                     "{normal: [mean, sd], bounds: [lo, hi]}");
    SweepDistribution d;
    d.key = key;
    d.line = line;
    int kinds = 0;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string k = Scalar(it->first, where);
      const int kl = LineOf(it->first);
      if (k == "uniform" || k == "log_uniform" || k == "normal") {
        ++kinds;
        d.kind = k == "uniform"       ? SweepDistribution::Kind::kUniform
                 : k == "log_uniform" ? SweepDistribution::Kind::kLogUniform
                                      : SweepDistribution::Kind::kNormal;
        std::tie(d.a, d.b) = Pair(it->second, where + ": " + k);
      } else if (k == "bounds") {
        const auto [lo, hi] = Pair(it->second, where + ": bounds");
        d.low = lo;
        d.high = hi;
        if (!(lo < hi))
          Fail(kl, where + ": bounds need low < high (got " + Printf("%g, %g", lo, hi) + ")");
      } else {
        Fail(kl, where + ": unknown field '" + k +
                     "'; allowed: uniform, log_uniform, normal, bounds (normal only)");
      }
    }
    if (kinds != 1) Fail(line, where + ": give exactly one of uniform, log_uniform, normal");
    switch (d.kind) {
      case SweepDistribution::Kind::kUniform:
      case SweepDistribution::Kind::kLogUniform:
        if (d.low) Fail(line, where + ": bounds apply to normal only (uniform is bounded already)");
        if (!(d.a < d.b))
          Fail(line, where + ": an empty range (need low < high, got " +
                         Printf("%g, %g", d.a, d.b) + ")");
        if (d.kind == SweepDistribution::Kind::kLogUniform && !(d.a > 0))
          Fail(line, where + ": log_uniform bounds must be > 0 (got " + Printf("%g", d.a) + ")");
        break;
      case SweepDistribution::Kind::kNormal:
        if (!(d.b > 0))
          Fail(line,
               where + ": the standard deviation must be > 0 (got " + Printf("%g", d.b) + ")");
        break;
    }
    return d;
  }

  SweepSpec Parse(const std::string& text, const std::string& rig) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw UsageError(file_ + ":" + std::to_string(e.mark.line + 1) + ":" +
                       std::to_string(e.mark.column + 1) + ": YAML parse error: " + e.msg);
    } catch (const YAML::Exception& e) {
      throw UsageError(file_ + ": YAML error: " + e.what());
    }
    if (!root.IsMap())
      Fail(root.IsNull() ? 1 : LineOf(root),
           "a sweep file is a map with base:, grid:, monte_carlo:, criteria:, map: (see "
           "docs/stability_analysis.md)");
    ChooseRig(root, rig);
    SweepSpec spec;
    spec.file = file_;
    spec.rig = rig_;
    spec.rig_line = rig_line_;
    std::optional<YAML::Node> map_node;
    int map_line = 0;
    std::set<std::string> sections;
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string section = Scalar(it->first, "a section name");
      const int line = LineOf(it->first);
      if (!sections.insert(section).second) Fail(line, "section '" + section + "' is given twice");
      const YAML::Node v = it->second;
      if (section == "name") {
        spec.name = Scalar(v, "name");
      } else if (section == "rig") {
        continue;  // ChooseRig
      } else if (section == "base") {
        if (v.IsNull()) continue;
        if (!v.IsMap()) Fail(line, "base: expected a map of config keys (key: value)");
        FlattenBase(v, "", line, &spec.base);
      } else if (section == "grid") {
        if (v.IsNull()) continue;
        if (!v.IsMap()) Fail(line, "grid: expected a map KEY: values");
        for (auto g = v.begin(); g != v.end(); ++g) {
          const int kl = LineOf(g->first);
          const std::string key = CheckKey(Scalar(g->first, "grid: a key"), kl, "grid");
          for (const SweepAxis& a : spec.grid)
            if (a.key == key)
              Fail(kl, "grid: key '" + key + "' is given twice (also on line " +
                           std::to_string(a.line) + ")");
          spec.grid.push_back(Axis(key, kl, g->second));
        }
      } else if (section == "monte_carlo") {
        if (!v.IsMap()) Fail(line, "monte_carlo: expected a map with runs:, seed:, parameters:");
        spec.monte_carlo.line = line;
        for (auto m = v.begin(); m != v.end(); ++m) {
          const std::string k = Scalar(m->first, "monte_carlo: a field");
          const int kl = LineOf(m->first);
          if (k == "runs") {
            spec.monte_carlo.runs = Count(m->second, "monte_carlo: runs", 1, 10000000);
          } else if (k == "seed") {
            spec.monte_carlo.seed = static_cast<std::uint64_t>(
                Count(m->second, "monte_carlo: seed", 0, std::numeric_limits<std::int64_t>::max()));
          } else if (k == "parameters") {
            if (!m->second.IsMap())
              Fail(kl, "monte_carlo: parameters: expected a map KEY: distribution");
            for (auto p = m->second.begin(); p != m->second.end(); ++p) {
              const int pl = LineOf(p->first);
              const std::string key =
                  CheckKey(Scalar(p->first, "monte_carlo: a parameter key"), pl, "monte_carlo");
              for (const SweepDistribution& d : spec.monte_carlo.parameters)
                if (d.key == key)
                  Fail(pl, "monte_carlo: parameter '" + key + "' is given twice (also on line " +
                               std::to_string(d.line) + ")");
              spec.monte_carlo.parameters.push_back(Distribution(key, pl, p->second));
            }
          } else {
            Fail(kl, "monte_carlo: unknown field '" + k + "'; allowed: runs, seed, parameters");
          }
        }
        if (spec.monte_carlo.runs == 0) Fail(line, "monte_carlo: runs: is missing");
        if (spec.monte_carlo.parameters.empty())
          Fail(line, "monte_carlo: parameters: is missing or empty");
      } else if (section == "criteria") {
        if (!v.IsMap()) Fail(line, "criteria: expected a map");
        for (auto c = v.begin(); c != v.end(); ++c) {
          const std::string k = Scalar(c->first, "criteria: a field");
          const int kl = LineOf(c->first);
          double* target = k == "converged_rms"    ? &spec.criteria.converged_rms
                           : k == "tail"           ? &spec.criteria.tail
                           : k == "force_bound"    ? &spec.criteria.force_bound
                           : k == "state_bound"    ? &spec.criteria.state_bound
                           : k == "sync_tolerance" ? &spec.criteria.sync_tolerance
                                                   : nullptr;
          if (!target)
            Fail(kl, "criteria: unknown field '" + k +
                         "'; allowed: converged_rms, tail, force_bound, state_bound, "
                         "sync_tolerance");
          *target = Number(c->second, "criteria: " + k);
          if (k == "converged_rms") spec.converged_rms_given = true;
          try {
            spec.criteria.Validate();
          } catch (const std::invalid_argument& e) {
            Fail(kl, std::string("criteria: ") + e.what());
          }
        }
      } else if (section == "map") {
        map_node.emplace(v);
        map_line = line;
      } else {
        Fail(line, "unknown section '" + section +
                       "'; allowed: name, rig, base, grid, monte_carlo, criteria, map");
      }
    }
    if (spec.grid.empty() && spec.monte_carlo.runs == 0)
      Fail(1, "the sweep has neither grid: nor monte_carlo: (nothing to sweep)");
    for (const SweepDistribution& d : spec.monte_carlo.parameters)
      for (const SweepAxis& a : spec.grid)
        if (a.key == d.key)
          Fail(d.line, "monte_carlo: key '" + d.key + "' is also a grid axis (line " +
                           std::to_string(a.line) + "); a key is swept one way");
    ParseMap(map_node, map_line, &spec);
    spec.warnings = warnings_;
    return spec;
  }

  void ParseMap(const std::optional<YAML::Node>& given, int line, SweepSpec* spec) const {
    auto is_axis = [&](const std::string& key) {
      return std::any_of(spec->grid.begin(), spec->grid.end(),
                         [&](const SweepAxis& a) { return a.key == key; });
    };
    if (!given) {
      if (spec->grid.empty()) return;
      StabilityMapSpec map;
      map.x_key = spec->grid[0].key;
      if (spec->grid.size() > 1) map.y_key = spec->grid[1].key;
      spec->map = map;
      return;
    }
    const YAML::Node node = *given;
    if (!node.IsMap()) Fail(line, "map: expected {x: KEY, y: KEY, stable: [verdicts]}");
    StabilityMapSpec map;
    map.line = line;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string k = Scalar(it->first, "map: a field");
      const int kl = LineOf(it->first);
      if (k == "x" || k == "y") {
        const std::string given = Scalar(it->second, "map: " + k);
        const config::KeyEntry<diagrams::RigConfig>* e = keys_->Find(given);
        const std::string key = e ? e->key : given;
        if (!is_axis(key))
          Fail(kl,
               "map: " + k + ": '" + given + "' is not a grid key (a map's axes are grid axes)");
        (k == "x" ? map.x_key : map.y_key) = key;
      } else if (k == "stable") {
        if (!it->second.IsSequence() || it->second.size() == 0)
          Fail(kl, "map: stable: expected a non-empty list of verdicts");
        map.stable.clear();
        for (const YAML::Node& v : it->second) {
          try {
            map.stable.push_back(ParseVerdict(Scalar(v, "map: stable")));
          } catch (const std::invalid_argument& e) {
            Fail(LineOf(v), std::string("map: stable: ") + e.what());
          }
        }
      } else {
        Fail(kl, "map: unknown field '" + k + "'; allowed: x, y, stable");
      }
    }
    if (map.x_key.empty()) Fail(line, "map: x: is missing");
    if (map.x_key == map.y_key) Fail(line, "map: x and y are the same key '" + map.x_key + "'");
    spec->map = map;
  }

 private:
  std::string file_;
  const RigDefinition* rig_ = nullptr;
  int rig_line_ = 0;
  const config::KeyTable<diagrams::RigConfig>* keys_ = nullptr;
  std::vector<std::string> warnings_;
};

}  // namespace

SweepSpec ParseSweepSpec(const std::string& text, const std::string& file, const std::string& rig) {
  // The limits of every config file (size, depth, a second document, alias cycles and
  // expansion) on the events, before yaml-cpp builds a node of it.
  config::YamlConfigReader::CheckLimits(text, file);
  return Parser(file).Parse(text, rig);
}

SweepSpec ReadSweepSpec(const std::string& file, const std::string& rig) {
  return ParseSweepSpec(config::YamlConfigReader::ReadText(file), file, rig);
}

}  // namespace forcesync::study
