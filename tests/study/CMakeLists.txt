forcesync_test(study_tests DEPS forcesync_rigs forcesync_test_directory forcesync_test_builtin_rigs)

# `forcesync sweep` / `forcesync linearize` as a user runs them (real processes, real files), and
# the MPI check of issue 9 (`mpirun --allow-run-as-root --oversubscribe -np 2` on localhost, the
# merged table byte for byte the single-process one; label "mpi"; skipped without MPI).
if(TARGET forcesync)
  add_executable(sweep_cli_tests cli/sweep_command_test.cc)
  target_compile_options(sweep_cli_tests PRIVATE ${FORCESYNC_WARNINGS})
  target_include_directories(sweep_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(sweep_cli_tests PRIVATE FORCESYNC_BINARY="$<TARGET_FILE:forcesync>")
  if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
    target_compile_definitions(sweep_cli_tests PRIVATE FORCESYNC_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  target_link_libraries(sweep_cli_tests PRIVATE forcesync_test_directory nlohmann_json::nlohmann_json
    GTest::gmock GTest::gtest GTest::gtest_main)
  add_dependencies(sweep_cli_tests forcesync)
  gtest_discover_tests(sweep_cli_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "-*Mpi*" WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS unit TIMEOUT 300)
  gtest_discover_tests(sweep_cli_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "*Mpi*" WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS mpi TIMEOUT 300)
endif()
