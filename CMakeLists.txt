cmake_minimum_required(VERSION 3.25)
project(forcesync VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FORCESYNC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FORCESYNC_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Simbody 3.7 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)

# Our own code compiles warning-free; third-party headers come in as SYSTEM so theirs do not count.
# -Wno-restrict: GCC 12's -Wrestrict misfires inside std::string's operator+ at -O3 (GCC bugs
# 105329, 105651: "accessing 9223372036854775810 or more bytes"), whatever the code around it.
set(FORCESYNC_WARNINGS -Wall -Wextra -Werror)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND FORCESYNC_WARNINGS -Wno-restrict)
endif()

include(cmake/forcesync.cmake)

add_subdirectory(config)
add_subdirectory(systems/framework)
add_subdirectory(systems/simulation)
add_subdirectory(live)
add_subdirectory(systems/primitives)
add_subdirectory(control)
add_subdirectory(plants)
add_subdirectory(hardware)
add_subdirectory(analysis)
add_subdirectory(diagrams)
add_subdirectory(study)
add_subdirectory(emulation)
add_subdirectory(rigs)
# Optional MPI (OpenMPI from Debian: libopenmpi-dev): `mpirun -np N forcesync sweep …` splits a
# sweep's runs over the ranks (study/mpi_session.h). Without it the build is the same and sweeps
# split with --shard instead.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_compile_definitions(forcesync_study PRIVATE FORCESYNC_WITH_MPI)
  target_link_libraries(forcesync_study PRIVATE $<BUILD_INTERFACE:MPI::MPI_CXX>)
  message(STATUS "forcesync: MPI found: sweeps can run under mpirun")
endif()
add_subdirectory(apps)
add_subdirectory(examples)

# cmake --install: the libraries, their headers and a CMake package, so that a downstream project
# can find_package(forcesync) and target_link_libraries(app PRIVATE forcesync::diagrams).
include(CMakePackageConfigHelpers)
install(EXPORT forcesyncTargets NAMESPACE forcesync:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/forcesync)
configure_package_config_file(cmake/forcesyncConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/forcesyncConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/forcesync)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/forcesyncConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/forcesyncConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/forcesyncConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/forcesync)

if(FORCESYNC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(FORCESYNC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)
