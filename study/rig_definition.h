#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "diagrams/closed_loop.h"
#include "diagrams/rig_config.h"
#include "study/bound_check.h"
#include "study/known_instabilities.h"
#include "study/run_budget.h"
#include "study/run_result.h"

namespace forcesync::systems {
class Logger;
}  // namespace forcesync::systems

namespace forcesync::study {

class RigHardware;
class RigEmulation;
class StudyDefinition;

/// The trajectory columns of a rig's standard signals, which the generic metrics, verdicts,
/// comparisons and plots read by role (the rig's AddTrajectoryColumns logs them under these names).
struct TrajectoryRoles {
  std::string force = "f";       ///< the interaction force (the theorems' f) [force unit]
  std::string position = "x";    ///< x along the interaction axis
  std::string velocity;          ///< ẋ ("": not logged; RigDefinition::InteractionVelocity)
  std::string intention = "xh";  ///< x_h ("" where the world has none)
  std::string command = "xd";    ///< the outer loop's x_d
  int columns = 24;              ///< an upper bound of the logged values per row (run budgets)
};

/// One of a rig's metrics: its key, unit and label (RunMetric's), and how it is computed from a
/// run's trajectory (NaN where the run has no data for it).
struct MetricDefinition {
  std::string key;
  std::string unit;
  std::string label;
  std::function<double(const RunResult&)> compute;
};

/// A robot as every command sees it — one registration (RigRegistry) that declares, once,
/// everything rig-specific: its configuration (diagrams::RigConfig: its keys, defaults, ranges,
/// units and when each applies), its loop (the controller and the simulated world, the signals'
/// roles), its trajectory columns and metrics, its checks before a run, its figures, its study
/// (`forcesync paper`), and its robot and emulator where it has them. `simulate`, `paper`,
/// `sweep`, `linearize`, `keys`, `hardware` and `emulate` are written once over this interface;
/// `--rig NAME` (and a sweep file's `rig:`) selects the registration.
///
/// The arm (Section 5.1) and the wrist (Section 5.2) are two registrations (rigs/); a user's rig is
/// a third (tests/study/third_rig_test.cc defines one in a hundred lines). Implementations are
/// immutable and shared between threads.
class RigDefinition {
 public:
  virtual ~RigDefinition() = default;

  /// What --rig takes: lower-case letters, digits, '-' and '_'.
  virtual std::string_view name() const = 0;
  /// One line: "the paper's simulated two-link arm (Section 5.1)".
  virtual std::string_view description() const = 0;
  /// A config at the rig's defaults.
  virtual std::unique_ptr<diagrams::RigConfig> NewConfig() const = 0;

  /// The rig's controller: measurements in, a command out (a diagram of its own; its outer loop's
  /// outputs exported: diagrams::ExportOuterLoopOutputs). Throws for a bad config.
  virtual std::unique_ptr<systems::Diagram> BuildController(
      const diagrams::RigConfig& config) const = 0;
  /// The simulated world behind the controller's boundary (the same port names as the robot's).
  virtual std::unique_ptr<systems::Diagram> BuildWorld(const diagrams::RigConfig& config) const = 0;
  /// Fills the world's signals of a closed loop (force, measured force, position, intention) from
  /// its world's ports, whichever world it is: a world without a true force (the robot) gives the
  /// measured one, one without an intention none.
  virtual void FillWorldSignals(diagrams::ClosedLoop* loop) const = 0;

  /// The closed loop of `config` (valid): the controller against the simulated world.
  diagrams::ClosedLoop BuildLoop(const diagrams::RigConfig& config) const;
  /// The same controller against `world` (the robot's, an emulator's, a test's): a world is
  /// chosen, never wired into the controller's builder.
  diagrams::ClosedLoop BuildLoopWith(const diagrams::RigConfig& config,
                                     std::unique_ptr<systems::Diagram> world) const;
  virtual TrajectoryRoles roles() const = 0;
  /// Adds the rig's trajectory columns (those of roles() among them) to `log`.
  virtual void AddTrajectoryColumns(const diagrams::ClosedLoop& loop,
                                    const diagrams::RigConfig& config,
                                    systems::Logger* log) const = 0;
  /// ẋ at every logged row, for the human-effort metrics: the roles().velocity column by default.
  virtual std::vector<double> InteractionVelocity(const RunResult& result) const;
  /// The rig's metrics besides those of the interaction force (RunResult::metrics, summary.json's
  /// metrics, the sweep table's columns, the study report's), each computed from a run.
  virtual std::vector<MetricDefinition> Metrics() const;
  /// The estimate columns whose largest magnitude is RunResult::max_abs_estimate (the laws'
  /// x̂_h, ĉ_h, k̂1, k̂2 by default; the arm adds its inner loop's Υ̂).
  virtual std::vector<std::string> EstimateColumns() const;
  /// What a run of `config` may cost: its clocks (RigConfig::Clocks) logging the rig's columns.
  RunBudget BudgetOf(const diagrams::RigConfig& config) const;

  /// The regions where the docs show the paper's laws to be unstable that `config` is in.
  virtual std::vector<KnownInstability> KnownInstabilities(const diagrams::RigConfig& config) const;

  /// Writes the PNG plots of one run into `dir` and returns their names (none for fewer than two
  /// rows). The default draws the interaction force, the position against the intention and the
  /// command, and the estimates.
  virtual std::vector<std::string> WriteRunPlots(const RunResult& result,
                                                 const std::filesystem::path& dir) const;

  /// The study of `forcesync paper --rig NAME`, or null (then `paper` refuses the rig).
  virtual const StudyDefinition* study() const { return nullptr; }
  /// The robot (`forcesync hardware --rig NAME`), or null.
  virtual const RigHardware* hardware() const { return nullptr; }
  /// The emulated robot (`forcesync emulate --rig NAME`), or null.
  virtual const RigEmulation* emulation() const { return nullptr; }
};

/// The rigs by name. Global() holds what a program registered (the forcesync tool registers the
/// arm and the wrist, rigs::RegisterBuiltInRigs); a test or a user's program registers its own.
/// Register before running: lookups are not locked.
class RigRegistry {
 public:
  static RigRegistry& Global();

  /// Adds `rig`; std::invalid_argument if its name is malformed or taken. The registry owns it.
  void Register(std::unique_ptr<RigDefinition> rig);
  /// The rig called `name`, or nullptr.
  const RigDefinition* Find(std::string_view name) const;
  /// The rig called `name`; UsageError "--rig: 'x' is unknown; allowed: arm, wrist" otherwise.
  const RigDefinition& Get(std::string_view name) const;
  /// The rig `config` belongs to (by its rig_name); UsageError if it is not registered.
  const RigDefinition& Of(const diagrams::RigConfig& config) const;
  std::vector<std::string> Names() const;

 private:
  std::vector<std::unique_ptr<RigDefinition>> rigs_;
};

/// "scenario / law", e.g. "point-to-point / adaptive".
std::string RunLabel(const diagrams::RigConfig& config);

}  // namespace forcesync::study
