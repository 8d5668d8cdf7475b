# The dependency rules of the hardware drivers, the device emulators and diagrams/ (DESIGN.md,
# "Dependencies"), on the sources' #include lines (check_includes.cmake).
add_test(NAME HardwareEmulationLayering
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
set_tests_properties(HardwareEmulationLayering PROPERTIES LABELS unit)
