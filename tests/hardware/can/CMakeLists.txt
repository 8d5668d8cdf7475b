# Tests of hardware/can: codecs against byte strings written from the specifications, transports
# over real pseudo-terminals and UDP on 127.0.0.1. Linked with the counting allocator (the
# no-allocation tests need it).
forcesync_test(hardware_can_tests DEPS forcesync_hardware_can forcesync_test_support
               forcesync_test_udp_port)
target_sources(hardware_can_tests PRIVATE can_test_util.cc)
