# emulation/: the rig emulator (`forcesync emulate`): the EPOS2 node and Net F/T box emulators of
# hardware/ around the simulated wrist of diagrams/, with fault injection and a JSON-lines event
# log (docs/rig_emulator.md). It sits above both: hardware/ stays free of the simulator.
forcesync_library(forcesync_emulation DEPS forcesync_diagrams forcesync_config
  forcesync_hardware_epos2 forcesync_hardware_netft)
