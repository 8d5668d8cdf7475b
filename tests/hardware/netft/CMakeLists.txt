# Tests of hardware/netft: the RDT codec against byte strings from ATI's protocol description, the
# client against hand-written datagrams on 127.0.0.1 only (the box emulator's own tests, with the
# client as its peer, are tests/emulation/devices/).
forcesync_test(hardware_netft_tests DEPS forcesync_hardware_netft forcesync_test_support)
