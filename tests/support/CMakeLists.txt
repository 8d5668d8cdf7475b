# Linked into test executables that count heap allocations (OBJECT library so that the replacement
# allocation functions are always linked in).
add_library(forcesync_test_support OBJECT counting_allocator.cc)
target_include_directories(forcesync_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(forcesync_test_support PRIVATE ${FORCESYNC_WARNINGS})

# `forcesync emulate` as a process, for the CLI tests that run against it.
add_library(forcesync_test_emulate_process STATIC emulate_process.cc)
target_include_directories(forcesync_test_emulate_process PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(forcesync_test_emulate_process PRIVATE ${FORCESYNC_WARNINGS})
target_link_libraries(forcesync_test_emulate_process PUBLIC nlohmann_json::nlohmann_json GTest::gtest
                                                            forcesync_test_udp_port)

# A fresh temporary directory per test (tests/support/test_directory.h).
add_library(forcesync_test_directory STATIC test_directory.cc)
target_include_directories(forcesync_test_directory PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(forcesync_test_directory PRIVATE ${FORCESYNC_WARNINGS})
target_link_libraries(forcesync_test_directory PUBLIC GTest::gtest)

# A free UDP port on loopback (tests/support/free_udp_port.h).
add_library(forcesync_test_udp_port STATIC free_udp_port.cc)
target_include_directories(forcesync_test_udp_port PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(forcesync_test_udp_port PRIVATE ${FORCESYNC_WARNINGS})

# The built-in rigs registered before main() (tests that name a rig); OBJECT so that the
# registration is always linked in.
add_library(forcesync_test_builtin_rigs OBJECT builtin_rigs.cc)
target_compile_options(forcesync_test_builtin_rigs PRIVATE ${FORCESYNC_WARNINGS})
target_link_libraries(forcesync_test_builtin_rigs PUBLIC forcesync_rigs)

# Code and programs run where socket(2) kills them (tests/support/no_sockets.h): refusals that
# must come before anything is opened.
add_library(forcesync_test_no_sockets STATIC no_sockets.cc)
target_include_directories(forcesync_test_no_sockets PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(forcesync_test_no_sockets PRIVATE ${FORCESYNC_WARNINGS})
target_link_libraries(forcesync_test_no_sockets PUBLIC forcesync_test_emulate_process)
