# study/: every command written once over the rig interface (study::RigDefinition and its
# registry): run plans and the checks before a run, the generic run and its metrics, outputs and
# summaries, the studies of `paper`, sweeps and Monte Carlo, linearisation, the hardware run.
# apps/forcesync only parses arguments and prints; rigs/ registers the robots.
forcesync_library(forcesync_study DEPS forcesync_diagrams forcesync_analysis forcesync_hardware_rig
  forcesync_emulation forcesync_config forcesync_live nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp)
