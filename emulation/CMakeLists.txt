# emulation/: the rig emulator (`forcesync emulate`): the device emulators of emulation/devices/
# around the simulated wrist of diagrams/ (SimulatedWristPhysics, here: the wrist world as the
# emulated drive's joint), with fault injection and a JSON-lines event log
# (docs/rig_emulator.md). It sits above hardware/ and diagrams/, so that neither depends on the
# other: hardware/ stays free of the simulator and diagrams/ of the hardware libraries.
add_subdirectory(devices)
forcesync_library(forcesync_emulation DEPS forcesync_diagrams forcesync_config
  forcesync_emulation_devices forcesync_hardware_epos2 forcesync_hardware_netft)
