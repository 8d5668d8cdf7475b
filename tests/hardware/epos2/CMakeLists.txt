# Tests of hardware/epos2. Tests whose name contains "Slow" (the 10 s runs at 1 kHz over the real
# slcan and cannelloni transports) get the ctest label "slow", the others "unit".
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(epos2_tests ${sources})
target_compile_options(epos2_tests PRIVATE ${FORCESYNC_WARNINGS})
target_link_libraries(epos2_tests PRIVATE forcesync_hardware_epos2 forcesync_emulation_devices
  forcesync_test_support
  GTest::gtest GTest::gtest_main)
# The plain-C++ example of docs/hardware_canopen.md, a program of its own, run by
# epos2_joint_example_test against the emulator.
add_executable(epos2_joint_example example/epos2_joint_example.cc)
target_compile_options(epos2_joint_example PRIVATE ${FORCESYNC_WARNINGS})
target_link_libraries(epos2_joint_example PRIVATE forcesync_hardware_epos2)
# The drive's peer in these tests: the EPOS2 node emulator (emulation/devices).
add_dependencies(epos2_tests epos2_joint_example)
target_compile_definitions(epos2_tests PRIVATE
  EPOS2_JOINT_EXAMPLE_EXE="$<TARGET_FILE:epos2_joint_example>"
  FORCESYNC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(epos2_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
  TEST_FILTER "-*Slow*"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS unit TIMEOUT 120)
gtest_discover_tests(epos2_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
  TEST_FILTER "*Slow*"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS slow TIMEOUT 300)
