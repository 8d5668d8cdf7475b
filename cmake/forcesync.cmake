# forcesync_library(<name> DEPS <public targets...> PRIVATE_DEPS <private targets...>)
# One static library per source folder, made of every .cc file in it. Include paths are rooted at the
# repository so that headers are included as "systems/framework/diagram.h".
function(forcesync_library name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  add_library(${name} STATIC ${sources} ${PROJECT_SOURCE_DIR}/cmake/empty.cc)
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${FORCESYNC_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

# forcesync_test(<name> DEPS <targets...>)
# One GoogleTest executable per tests/ folder, made of every *_test.cc in it, registered with ctest
# under the label "unit" plus LABELS (gtest_discover_tests takes one label value, so the extra labels
# are attached to the directory's tests).
function(forcesync_test name)
  cmake_parse_arguments(ARG "" "" "DEPS;LABELS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_compile_options(${name} PRIVATE ${FORCESYNC_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS unit ENVIRONMENT "FORCESYNC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(ARG_LABELS)
    set_property(DIRECTORY APPEND PROPERTY LABELS ${ARG_LABELS})
  endif()
endfunction()

# Simbody's headers warn under -Wall -Wextra: make them system headers.
add_library(forcesync_simbody INTERFACE)
target_include_directories(forcesync_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
target_link_libraries(forcesync_simbody INTERFACE ${Simbody_LIBRARIES})
