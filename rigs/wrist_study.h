#pragma once

#include "study/study_definition.h"

namespace forcesync::rigs {

/// The paper's experiment (Section 5.2) in simulation (`forcesync paper --rig wrist`,
/// docs/wrist_experiment.md): point to point impedance vs adaptive (γ = 0.06), periodic impedance
/// vs learning (γ = 0.36), arbitrary impedance vs network (γ = 0.01) — and, because at those gains
/// γ C_d < 1 makes the adaptive and network laws slower than damping control (§5–6), the same
/// laws with γ C_d > 1: adaptive at γ = 2/C_d, the network at γ = 0.25 and at the per-tick reading
/// γ/dt. The bounds are derived in docs/wrist_experiment.md §5 from the closed loop of each law
/// with the hand; figures in the spirit of Figs. 14–19.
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
