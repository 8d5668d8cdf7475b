# Tests of hardware/rig: the rig configurations (keys, missing and wrong values, reachability; the
# arm's against examples/rigs/emulated_arm.yaml), the wrist's and the arm's mechanics (their
# supervisors' samples, faults and refusals), and the whole rig — pre-flight, tare, the real-time
# control loop with the supervisor, the controlled and the quick stop, each fault — against the
# EPOS2 node emulator on a VirtualCanBus and the Net F/T box emulator on 127.0.0.1, in-process; the
# control loop allocates nothing per tick; the arm's JointRig (ArmMechanics) likewise on two emulated
# nodes on one bus (joint_rig_arm_test.cc). (plants: the arm's forward kinematics checked against
# the simulated plant's model.)
forcesync_test(hardware_rig_tests DEPS forcesync_hardware_rig forcesync_emulation_devices forcesync_plants
  forcesync_test_support
  forcesync_test_no_sockets SERIAL)
