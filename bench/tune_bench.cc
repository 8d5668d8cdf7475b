#include "diagrams/paper_case.h"
#include <iostream>
#include <chrono>
using namespace forcesync::diagrams;
int main(int argc, char** argv) {
  PaperLoopConfig c;
  for (int i = 1; i + 1 < argc; i += 2) c.SetValue(argv[i], argv[i + 1]);
  auto t0 = std::chrono::steady_clock::now();
  auto r = RunPaperCase(c);
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << r.status.message << " f0=" << r.force.initial_value << " fend=" << r.force.final_value
            << " rms=" << r.force.rms << " peak=" << r.force.peak_abs << " tbelow=" << r.force.time_below
            << " maxe=" << r.max_joint_error << " periods:";
  for (double v : r.force.rms_per_period) std::cout << " " << v;
  std::cout << "\n steps=" << r.stats.steps << " rhs=" << r.stats.rhs_evaluations << " events=" << r.stats.events
            << " wall=" << wall << " sim_wall=" << r.stats.wall_time << "\n";
}
