# The example programs are run as users run them, and their output is checked.
add_executable(examples_tests mass_spring_damper_test.cc paper_examples_test.cc)
target_compile_options(examples_tests PRIVATE ${FORCESYNC_WARNINGS})
target_compile_definitions(examples_tests PRIVATE
  MASS_SPRING_DAMPER_EXE="$<TARGET_FILE:mass_spring_damper>"
  POINT_TO_POINT_BY_HAND_EXE="$<TARGET_FILE:point_to_point_by_hand>"
  CUSTOM_ESTIMATOR_EXE="$<TARGET_FILE:custom_estimator>"
  ONE_CASE_METRICS_EXE="$<TARGET_FILE:one_case_metrics>")
target_link_libraries(examples_tests PRIVATE forcesync_test_directory GTest::gtest GTest::gtest_main)
add_dependencies(examples_tests mass_spring_damper point_to_point_by_hand custom_estimator
  one_case_metrics)
gtest_discover_tests(examples_tests DISCOVERY_MODE PRE_TEST
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS unit)
