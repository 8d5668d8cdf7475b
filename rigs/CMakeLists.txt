# rigs/: the registrations of the two robots of the paper as study::RigDefinition — the arm of
# Section 5.1 and the wrist of Section 5.2, with the wrist's robot (hardware/rig) and emulator
# (emulation/). Everything rig-specific is here (and in the configs, controllers and worlds of
# diagrams/); the commands of study/ and apps/ are written once over the interface.
forcesync_library(forcesync_rigs DEPS forcesync_study forcesync_emulation)
