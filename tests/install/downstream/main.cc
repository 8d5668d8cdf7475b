// Builds the arm's point-to-point loop from the installed headers and libraries, runs 1 s and
// prints the force metrics; also makes an EPOS2 unit conversion from the hardware library.
#include <cstdio>

#include "diagrams/arm_config.h"
#include "hardware/epos2/epos2_units.h"
#include "rigs/arm_rig.h"
#include "study/loop_run.h"
#include "study/run_output.h"

int main() {
  const forcesync::rigs::ArmRig arm;
  forcesync::diagrams::ArmConfig config;
  config.loop.duration = 1.0;
  config.arm.backend = forcesync::plants::ArmBackend::kClosedForm;
  const forcesync::study::RunResult r = forcesync::study::RunLoop(arm, config);
  if (!r.status.ok()) {
    std::fprintf(stderr, "run failed: %s\n", r.status.message.c_str());
    return 1;
  }
  std::printf("f(0) = %.4f N, f(1 s) = %.4f N\n", r.force.initial_value, r.force.final_value);
  std::printf("%s\n", forcesync::study::MetricsJson(arm, r).dump().c_str());
  forcesync::hardware::epos2::Epos2UnitConfig units;
  units.encoder_lines_per_revolution = 500;
  units.gear_ratio = 50.0;
  const double rad = forcesync::hardware::epos2::Epos2Units(units).CountsToPosition(100000);
  std::printf("100000 qc = %.6f rad at the joint\n", rad);
  return 0;
}
