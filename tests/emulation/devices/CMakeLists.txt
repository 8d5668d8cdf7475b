# Tests of emulation/devices: the EPOS2 node's services one by one (NMT, SDO server and object
# dictionary, SYNC and PDOs, heartbeats, EMCY, the CiA 402 state machine and modes) against frames
# written in the tests on a VirtualCanBus, the ideal joint, and the Net F/T box emulator against
# hardware/netft's client on 127.0.0.1; the emulators allocate nothing per frame or record.
forcesync_test(emulation_devices_tests DEPS forcesync_emulation_devices forcesync_test_support)
