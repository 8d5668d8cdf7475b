#pragma once

#include <memory>
#include <string>
#include <vector>

#include "diagrams/rig_config.h"
#include "study/sweep_spec.h"

namespace forcesync::study {

/// A sweep expanded into its runs and checked as a whole before anything runs or is written.
///
/// Runs are numbered 0 … size()−1: the grid points in the order of the file's axes (the first
/// axis varies slowest, like nested loops written in that order), and within each grid point the
/// Monte Carlo samples 0 … M−1 (M = monte_carlo.runs, 1 without Monte Carlo):
/// index = grid_point · M + sample. The config of run i is the base config (the defaults, then
/// the file's base: keys, then the --set assignments), then run i's grid values, then its drawn
/// values (shortest round-trip text, so the table shows exactly the double that ran), each
/// through the rig's key table (diagrams::RigConfig::SetValue).
///
/// fingerprint() identifies the sweep (base, sets, every run's values, criteria): --resume
/// continues only a directory whose plan has the same fingerprint.
class SweepPlan {
 public:
  /// Applies every run's values and validates every run's config; builds the first run's loop
  /// once (so what Validate() cannot see is refused too). Throws UsageError "FILE:LINE: …" naming
  /// the key and the value (and the run, for a value that is valid alone but not in its run);
  /// "--set …: …" for a bad --set, or a run that only the --set value makes invalid. A plan of
  /// more than `max_runs` runs (grid points × Monte Carlo samples) is refused before any is
  /// drawn or checked, naming --max-runs; kMaxRuns is the most --max-runs allows.
  static SweepPlan Make(SweepSpec spec, const std::vector<std::string>& sets = {},
                        long max_runs = kDefaultMaxRuns);
  /// Each run is drawn and checked before the first starts (≈ 110 bytes and 11 µs per run and
  /// parameter): 1e6 runs take ≈ 10 s and 100 MB to plan.
  static constexpr long kDefaultMaxRuns = 1000000;
  static constexpr long kMaxRuns = 100000000;

  SweepPlan() = default;
  SweepPlan(SweepPlan&&) = default;
  SweepPlan& operator=(SweepPlan&&) = default;

  const SweepSpec& spec() const { return spec_; }
  long size() const { return grid_points_ * samples_; }
  long grid_points() const { return grid_points_; }
  long samples_per_point() const { return samples_; }

  /// The keys that vary between runs: the grid axes, then the Monte Carlo parameters.
  const std::vector<std::string>& varied_keys() const { return varied_keys_; }
  /// Run `index`'s values of varied_keys(), as text.
  std::vector<std::string> Values(long index) const;
  /// Run `index`'s position on each grid axis (indices into SweepAxis::values).
  std::vector<long> GridCoordinates(long index) const;
  /// The rig every run is of (the sweep file's `rig:`).
  const RigDefinition& rig() const { return *spec_.rig; }
  /// The config of run `index` (valid: checked by Make).
  std::unique_ptr<diagrams::RigConfig> Config(long index) const;
  const diagrams::RigConfig& base() const { return *base_; }
  /// Where each base key was set ("FILE:LINE" or "--set k=v").
  const std::vector<std::pair<std::string, std::string>>& base_assignments() const {
    return base_assignments_;
  }
  /// 16 hex digits (FNV-1a 64 of the plan's canonical text).
  const std::string& fingerprint() const { return fingerprint_; }

 private:
  SweepSpec spec_;
  std::unique_ptr<diagrams::RigConfig> base_;
  std::vector<std::pair<std::string, std::string>> base_assignments_;  // key, value
  std::vector<std::string> varied_keys_;
  std::vector<std::vector<std::string>> samples_values_;  // [sample][parameter]
  long grid_points_ = 1;
  long samples_ = 1;
  std::string fingerprint_;
};

}  // namespace forcesync::study
