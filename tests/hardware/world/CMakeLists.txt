# Tests of hardware/world: the sensor-to-joint mapping against the moment written out by hand,
# the tare, and the EPOS2 joint and force/torque sensor blocks against the EPOS2 node emulator
# (VirtualCanBus) and the Net F/T box emulator (UDP on 127.0.0.1); the arm's blocks against two
# EPOS2 node emulators on one bus, and its world in a loop with diagrams::BuildArmController.
forcesync_test(hardware_world_tests DEPS forcesync_hardware_world forcesync_emulation_devices
  forcesync_diagrams forcesync_test_support)
