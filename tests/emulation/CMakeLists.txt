# Tests of emulation/ (the rig emulator as a library, in process: every *_test.cc here) and of
# `forcesync emulate` as a user runs it (cli/: a real process driven by a test master over a real
# pty and real UDP sockets on 127.0.0.1). Tests whose name contains "Slow" (the 10 s runs at
# 1 kHz) get the ctest label "slow", the others "unit".
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(emulation_tests ${sources})
target_compile_options(emulation_tests PRIVATE ${FORCESYNC_WARNINGS})
target_link_libraries(emulation_tests PRIVATE forcesync_emulation forcesync_rigs forcesync_test_support
  forcesync_test_directory nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
gtest_discover_tests(emulation_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
  TEST_FILTER "-*Slow*" WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS unit TIMEOUT 120)
gtest_discover_tests(emulation_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
  TEST_FILTER "*Slow*" WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS slow TIMEOUT 300 RUN_SERIAL TRUE)

# The CLI tests time a real process at 1 kHz against the wall clock: each runs alone (RUN_SERIAL),
# so that the suite's own parallel tests do not deschedule it.
if(TARGET forcesync)
  add_executable(emulate_cli_tests cli/emulate_command_test.cc)
  target_compile_options(emulate_cli_tests PRIVATE ${FORCESYNC_WARNINGS})
  target_compile_definitions(emulate_cli_tests PRIVATE FORCESYNC_BINARY="$<TARGET_FILE:forcesync>")
  target_link_libraries(emulate_cli_tests PRIVATE forcesync_hardware_epos2 forcesync_hardware_netft
    forcesync_test_emulate_process
    forcesync_test_directory nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  add_dependencies(emulate_cli_tests forcesync)
  gtest_discover_tests(emulate_cli_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "-*Slow*" WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS "unit" TIMEOUT 300 RUN_SERIAL TRUE)
  gtest_discover_tests(emulate_cli_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "*Slow*" WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS "slow" TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# The device emulators (emulation/devices), each against its protocol's client from hardware/.
add_subdirectory(devices)
