#include "study/rig_definition.h"

#include <cctype>
#include <stdexcept>

#include "study/run_plots.h"
#include "study/usage_error.h"

namespace forcesync::study {

diagrams::ClosedLoop RigDefinition::BuildLoop(const diagrams::RigConfig& config) const {
  return BuildLoopWith(config, BuildWorld(config));
}

diagrams::ClosedLoop RigDefinition::BuildLoopWith(const diagrams::RigConfig& config,
                                                  std::unique_ptr<systems::Diagram> world) const {
  config.Validate();
  diagrams::ClosedLoop loop = diagrams::CloseLoop(
      std::string(name()) + "_" + std::string(diagrams::ToString(config.loop.scenario)) + "_" +
          config.loop.law,
      BuildController(config), std::move(world));
  FillWorldSignals(&loop);
  return loop;
}

std::vector<double> RigDefinition::InteractionVelocity(const RunResult& result) const {
  return result.Column(roles().velocity);
}

std::vector<MetricDefinition> RigDefinition::Metrics() const { return {}; }

RunBudget RigDefinition::BudgetOf(const diagrams::RigConfig& config) const {
  return RunBudget::Of(config, config.Clocks(), roles().columns);
}

std::vector<std::string> RigDefinition::EstimateColumns() const {
  return {"xh_hat", "ch_hat", "k1_hat", "k2_hat"};
}

std::vector<KnownInstability> RigDefinition::KnownInstabilities(const diagrams::RigConfig&) const {
  return {};
}

std::vector<std::string> RigDefinition::WriteRunPlots(const RunResult& result,
                                                      const std::filesystem::path& dir) const {
  RunPlots plots(result, RunLabel(*result.config), dir);
  const TrajectoryRoles r = roles();
  const diagrams::InteractionUnits u = result.config->units();
  plots.AddPosition(r, "position.png", "position", u.position);
  plots.AddForce(r, "force.png", r.force, u.force);
  plots.AddEstimates(r, u.position);
  plots.AddStability();
  return plots.Write();
}

RigRegistry& RigRegistry::Global() {
  static RigRegistry* registry = new RigRegistry();  // never destroyed: rigs outlive every config
  return *registry;
}

void RigRegistry::Register(std::unique_ptr<RigDefinition> rig) {
  if (!rig) throw std::invalid_argument("RigRegistry::Register: no rig");
  const std::string name(rig->name());
  bool well_formed = !name.empty();
  for (char c : name)
    well_formed =
        well_formed && (std::islower(static_cast<unsigned char>(c)) ||
                        std::isdigit(static_cast<unsigned char>(c)) || c == '_' || c == '-');
  if (!well_formed)
    throw std::invalid_argument("rig '" + name +
                                "': a name is lower-case letters, digits, '_' and '-'");
  if (Find(name) != nullptr)
    throw std::invalid_argument("rig '" + name + "' is registered already");
  rigs_.push_back(std::move(rig));
}

const RigDefinition* RigRegistry::Find(std::string_view name) const {
  for (const auto& r : rigs_)
    if (r->name() == name) return r.get();
  return nullptr;
}

const RigDefinition& RigRegistry::Get(std::string_view name) const {
  if (const RigDefinition* r = Find(name)) return *r;
  std::string allowed;
  for (const auto& r : rigs_) allowed += (allowed.empty() ? "" : ", ") + std::string(r->name());
  throw UsageError("--rig: '" + std::string(name) + "' is unknown; allowed: " +
                   (allowed.empty() ? std::string("(no rig is registered)") : allowed));
}

const RigDefinition& RigRegistry::Of(const diagrams::RigConfig& config) const {
  return Get(config.rig_name());
}

std::vector<std::string> RigRegistry::Names() const {
  std::vector<std::string> names;
  for (const auto& r : rigs_) names.emplace_back(r->name());
  return names;
}

std::string RunLabel(const diagrams::RigConfig& config) {
  return std::string(diagrams::ToString(config.loop.scenario)) + " / " + config.loop.law;
}

}  // namespace forcesync::study
