# emulation/devices: the emulated devices of the rig, each speaking its protocol on a real
# transport — one maxon EPOS2 node (CiA 301/402 services composed by Epos2NodeEmulator, around a
# DrivePhysics joint; IdealJointPhysics for tests) and one ATI Net F/T box (RDT over UDP). They
# depend on the drivers' libraries for the protocol encodings and on nothing of the simulator, so
# that the drivers' tests can use them as their peers; the rig emulator (emulation/) puts them
# around the simulated wrist.
forcesync_library(forcesync_emulation_devices DEPS forcesync_hardware_epos2
  forcesync_hardware_netft)
