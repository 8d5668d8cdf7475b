#pragma once

#include "study/study_definition.h"

namespace forcesync::rigs {

/// The simulation study of Section 5.1 (`forcesync paper --rig arm`): six runs — point-to-point
/// impedance vs the adaptive law (15 s), periodic impedance vs the learning law (20 s), arbitrary
/// impedance vs the network law (4 s) — the acceptance bounds of docs/equations.md §8 and
/// docs/controller_recipe.md §8 (f(0), |f(end)|, the settling ratio, the joint error, the
/// learning law's per-period RMS, the network's RMS against impedance's) and figures in the spirit
/// of the paper's Figs. 4–12.
class ArmStudy final : public study::StudyDefinition {
 public:
  std::string title() const override;
  std::vector<std::string> introduction() const override;
  std::vector<study::StudyCase> Cases(const diagrams::RigConfig& base) const override;
  std::vector<study::BoundCheck> Bounds(const study::Study& study) const override;
  std::vector<study::StudyFigure> Figures(const study::Study& study) const override;
  std::vector<std::string> FigureSections() const override;
};

}  // namespace forcesync::rigs
