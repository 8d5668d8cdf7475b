#pragma once

#include "study/study_definition.h"

namespace forcesync::rigs {

/// The paper's experiment (Section 5.2) in simulation (`forcesync paper --rig wrist`,
/// docs/wrist_experiment.md): point to point impedance vs adaptive (γ = 0.06), periodic impedance
/// vs learning (γ = 0.36), arbitrary impedance vs network (γ = 0.01, p = 10). The experiment's
/// claims are judged in the per-tick reading of γ (control::GammaReading::kPerTick, the continuous
/// gain γ/dt) with the corrected ĉ_h law, a boundary layer and a projection of ĉ_h, k̂1, k̂2 (§6),
/// each law's run repeated for 10× the paper's duration; the continuous reading's runs (the paper's
/// laws as printed, where γ C_d < 1 makes the adaptive and network laws slower than damping
/// control) are beside them with their own bounds. The bounds are derived in
/// docs/wrist_experiment.md §5–6; figures in the spirit of Figs. 14–19.
class WristStudy final : public study::StudyDefinition {
 public:
  std::string title() const override;
  std::vector<std::string> introduction() const override;
  std::vector<study::StudyCase> Cases(const diagrams::RigConfig& base) const override;
  std::vector<study::BoundCheck> Bounds(const study::Study& study) const override;
  std::vector<study::StudyFigure> Figures(const study::Study& study) const override;
  std::vector<std::string> FigureSections() const override;
};

}  // namespace forcesync::rigs
