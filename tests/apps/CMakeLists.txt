# The forcesync tool, run as users run it (a real process, real files in a temporary directory).
# Tests whose name contains "Slow" (the full `paper` study, ≈ 6–10 s) get the ctest label "slow";
# the others "unit". All of them also "cli".
if(TARGET forcesync)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  add_executable(apps_tests ${sources})
  target_compile_options(apps_tests PRIVATE ${FORCESYNC_WARNINGS})
  target_compile_definitions(apps_tests PRIVATE FORCESYNC_BINARY="$<TARGET_FILE:forcesync>"
    FORCESYNC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(apps_tests PRIVATE forcesync_rigs forcesync_emulation_devices
    forcesync_test_emulate_process forcesync_test_directory forcesync_test_no_sockets
    nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  add_dependencies(apps_tests forcesync)
  # One label per discovery call: a list value ("unit;cli") is split by gtest_discover_tests into
  # separate property arguments. "cli" comes from the directory property instead.
  set_property(DIRECTORY APPEND PROPERTY LABELS cli)
  gtest_discover_tests(apps_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "-*Slow*:HardwareAgainstEmulate.*:HardwareStop.*:HardwareCommandWithEmulate.*:*ArmHardware*"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS unit TIMEOUT 120)
  gtest_discover_tests(apps_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "*Slow*-HardwareAgainstEmulate.*"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS slow TIMEOUT 600)
  # Ctrl-C in each phase of `forcesync hardware` against `forcesync emulate` (a few seconds each):
  # the phase is hit by timing against the wall clock, so each runs alone.
  gtest_discover_tests(apps_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "HardwareStop.*"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS unit TIMEOUT 120 RUN_SERIAL TRUE)
  # `forcesync hardware` against `forcesync emulate` for a few seconds (the monitors, the dry
  # run's margin): 1 kHz deadlines against the wall clock, so each runs alone.
  gtest_discover_tests(apps_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "HardwareCommandWithEmulate.*"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS unit TIMEOUT 180 RUN_SERIAL TRUE)
  # The arm against `forcesync emulate --rig arm` (each fault of either node, the dry run, the
  # monitors, position mode; a few seconds each): 1 kHz deadlines against the wall clock, so each
  # runs alone.
  gtest_discover_tests(apps_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "*ArmHardware*"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS unit TIMEOUT 180 RUN_SERIAL TRUE)
  # `forcesync hardware` against `forcesync emulate` at 1 kHz for each case's full length (≈ 15,
  # 80 and 15 s per transport) and the heartbeat test: two processes keeping deadlines against
  # the wall clock, so each runs alone.
  gtest_discover_tests(apps_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "HardwareAgainstEmulate.*"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS slow TIMEOUT 600 RUN_SERIAL TRUE)
endif()
