#include "study/sweep_plan.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <stdexcept>

#include "config/config_request.h"
#include "study/monte_carlo_sampler.h"
#include "study/rig_definition.h"
#include "study/run_output.h"
#include "study/usage_error.h"

namespace forcesync::study {
namespace {

std::string ShortestText(double v) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, ptr);
}

class Fnv {
 public:
  void Add(const std::string& s) {
    for (unsigned char c : s) {
      h_ ^= c;
      h_ *= 0x100000001b3ULL;
    }
    h_ ^= 0xff;  // a separator no text contains
    h_ *= 0x100000001b3ULL;
  }
  std::string Hex() const { return Printf("%016llx", static_cast<unsigned long long>(h_)); }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace

std::vector<long> SweepPlan::GridCoordinates(long index) const {
  long point = index / samples_;
  std::vector<long> c(spec_.grid.size());
  for (size_t a = spec_.grid.size(); a-- > 0;) {
    const long n = static_cast<long>(spec_.grid[a].values.size());
    c[a] = point % n;
    point /= n;
  }
  return c;
}

std::vector<std::string> SweepPlan::Values(long index) const {
  std::vector<std::string> v;
  const std::vector<long> c = GridCoordinates(index);
  for (size_t a = 0; a < spec_.grid.size(); ++a) v.push_back(spec_.grid[a].values[c[a]]);
  if (spec_.monte_carlo.runs > 0) {
    const auto& s = samples_values_[static_cast<size_t>(index % samples_)];
    v.insert(v.end(), s.begin(), s.end());
  }
  return v;
}

std::unique_ptr<diagrams::RigConfig> SweepPlan::Config(long index) const {
  std::unique_ptr<diagrams::RigConfig> config = base_->Clone();
  const std::vector<std::string> values = Values(index);
  for (size_t k = 0; k < values.size(); ++k) config->SetValue(varied_keys_[k], values[k]);
  return config;
}

SweepPlan SweepPlan::Make(SweepSpec spec, const std::vector<std::string>& sets, long max_runs) {
  SweepPlan plan;
  const std::string file = spec.file;  // a copy: spec is moved into the plan below
  auto at = [&](int line) { return file + ":" + std::to_string(line) + ": "; };
  plan.base_ = spec.rig->NewConfig();
  for (const config::YamlItem& item : spec.base) {
    try {
      plan.base_->SetValue(item.key, item.value);
    } catch (const std::exception& e) {
      throw UsageError(at(item.line) + "base: " + e.what());
    }
    plan.base_assignments_.emplace_back(item.key, item.value);
  }
  std::vector<std::pair<std::string, std::string>> set_keys;  // canonical key, the --set
  for (const std::string& set : sets) {
    const auto [given, value] = config::SplitAssignment(set);
    config::KeyAssignment done;
    try {
      done = plan.base_->SetValue(given, value);
    } catch (const std::exception& e) {
      throw UsageError("--set " + set + ": " + e.what());
    }
    if (!done.warning.empty()) spec.warnings.push_back("--set " + set + ": " + done.warning);
    plan.base_assignments_.emplace_back(done.key, value);
    set_keys.emplace_back(done.key, set);
  }
  if (!spec.converged_rms_given)
    spec.criteria.converged_rms = plan.base_->loop.monitors.converged_rms;
  // Each grid value alone, so that a bad value is named with its own line.
  for (const SweepAxis& axis : spec.grid) {
    plan.varied_keys_.push_back(axis.key);
    for (size_t i = 0; i < axis.values.size(); ++i) {
      std::unique_ptr<diagrams::RigConfig> probe = plan.base_->Clone();
      try {
        probe->SetValue(axis.key, axis.values[i]);
      } catch (const std::exception& e) {
        throw UsageError(at(axis.value_lines[i]) + "grid: " + e.what());
      }
    }
    if (plan.grid_points_ > kMaxRuns / static_cast<long>(axis.values.size()))
      throw UsageError(at(axis.line) + "grid: more than 1e8 grid points");
    plan.grid_points_ *= static_cast<long>(axis.values.size());
  }
  if (max_runs < 1 || max_runs > kMaxRuns)
    throw UsageError(
        Printf("--max-runs %ld is out of range; allowed: 1 to %ld", max_runs, kMaxRuns));
  const long runs = plan.grid_points_ * std::max(1L, spec.monte_carlo.runs);
  if (runs > max_runs)
    throw UsageError(
        at(spec.monte_carlo.runs > 0 ? spec.monte_carlo.line : spec.grid.front().line) +
        Printf("the sweep has %ld runs (%ld grid point(s) x %ld sample(s)), over the limit of %ld "
               "runs: every run is drawn and checked before the first starts (about 110 bytes "
               "and 11 us per run and parameter); raise the limit with --max-runs (at most %ld)",
               runs, plan.grid_points_, std::max(1L, spec.monte_carlo.runs), max_runs, kMaxRuns));
  if (spec.monte_carlo.runs > 0) {
    plan.samples_ = spec.monte_carlo.runs;
    const MonteCarloSampler sampler(spec.monte_carlo.seed);
    for (const SweepDistribution& d : spec.monte_carlo.parameters)
      plan.varied_keys_.push_back(d.key);
    plan.samples_values_.resize(static_cast<size_t>(plan.samples_));
    for (long s = 0; s < plan.samples_; ++s)
      for (const SweepDistribution& d : spec.monte_carlo.parameters) {
        try {
          plan.samples_values_[static_cast<size_t>(s)].push_back(ShortestText(sampler.Draw(d, s)));
        } catch (const std::exception& e) {
          throw UsageError(at(d.line) + e.what());
        }
      }
  }
  plan.spec_ = std::move(spec);

  // Every run's config, whole: a value may be valid alone and not with the others (a learning
  // period that is not a whole number of this run's controller periods).
  // Where the value an error names was set: its grid axis or distribution, else the --set that
  // gave it (over the file's base), else its base: line, else the first axis.
  const int first_line =
      !plan.spec_.grid.empty() ? plan.spec_.grid.front().line : plan.spec_.monte_carlo.line;
  auto where = [&](const std::string& message) {
    for (const SweepAxis& a : plan.spec_.grid)
      if (message.rfind(a.key, 0) == 0) return at(a.line);
    for (const SweepDistribution& d : plan.spec_.monte_carlo.parameters)
      if (message.rfind(d.key, 0) == 0) return at(d.line);
    for (const auto& [key, set] : set_keys)
      if (message.rfind(key, 0) == 0) return "--set " + set + ": ";
    for (const config::YamlItem& b : plan.spec_.base)
      if (message.rfind(b.key, 0) == 0) return at(b.line);
    return at(first_line);
  };
  for (long i = 0; i < plan.size(); ++i) {
    auto describe = [&] {
      const std::vector<std::string> v = plan.Values(i);
      std::string s;
      for (size_t k = 0; k < v.size(); ++k)
        s += (k ? ", " : "") + plan.varied_keys_[k] + "=" + v[k];
      return "run " + std::to_string(i) + " (" + s + "): ";
    };
    std::unique_ptr<diagrams::RigConfig> config;
    try {
      config = plan.Config(i);
    } catch (const std::exception& e) {
      throw UsageError(where(e.what()) + describe() + e.what());
    }
    try {
      config->Validate();
    } catch (const std::exception& e) {
      throw UsageError(where(e.what()) + describe() + e.what());
    }
    if (i == 0) {
      try {
        plan.rig().BuildLoop(*config);
      } catch (const std::exception& e) {
        throw UsageError(at(first_line) + describe() + e.what());
      }
    }
  }

  Fnv h;
  h.Add("forcesync sweep plan v2");  // v2: the plan names its rig
  h.Add("rig " + std::string(plan.rig().name()));
  for (const auto& [k, v] : plan.base_assignments_) h.Add(k + "=" + v);
  for (const SweepAxis& a : plan.spec_.grid) {
    h.Add("axis " + a.key);
    for (const std::string& v : a.values) h.Add(v);
  }
  h.Add("samples " + std::to_string(plan.samples_));
  for (const auto& s : plan.samples_values_)
    for (const std::string& v : s) h.Add(v);
  for (const std::string& k : plan.varied_keys_) h.Add(k);
  const VerdictCriteria& c = plan.spec_.criteria;
  h.Add(Printf("criteria %.17g %.17g %.17g %.17g %.17g", c.converged_rms, c.tail, c.force_bound,
               c.state_bound, c.sync_tolerance));
  plan.fingerprint_ = h.Hex();
  return plan;
}

}  // namespace forcesync::study
