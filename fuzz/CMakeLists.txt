# fuzz/: libFuzzer targets and their corpora.
#
# Convention (add a target by adding files; this file needs no edit):
#   fuzz/<name>_fuzz.cc    defines extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t)
#                          (and may define LLVMFuzzerInitialize). It must never crash, hang or leak on
#                          any input, and traps (__builtin_trap) when an invariant of the code under
#                          test breaks, so that the fuzzer reports it.
#   fuzz/corpus/<name>/    its seed inputs, plus every crashing or malformed input ever found (keep
#                          them: they are the regression tests).
#   Libraries: every target links FORCESYNC_FUZZ_LIBRARIES — each hardware library that exists —
#   plus fuzz_libraries_<name> if set below (a target that needs e.g. forcesync_study names it
#   there). A target whose libraries do not all exist yet is skipped, with a message.
#
# Normal build (any compiler): fuzz_replay_<name> runs every file of fuzz/corpus/<name>/ through
# the target once, registered with ctest as fuzz_corpus_<name> (label fuzz-corpus). The ctest test
# "fuzz" (label fuzz) runs scripts/fuzz.sh: a clang build of the real fuzzers in a build directory
# of its own, each run for a bounded time.
#
# -DFORCESYNC_FUZZ=ON (clang++ only): <name>_fuzz, a libFuzzer executable built with
# -fsanitize=fuzzer,address,undefined, the libraries it links instrumented with
# -fsanitize=fuzzer-no-link,address,undefined; the target fuzz_targets builds them all. No replay
# executables and no ctest tests in that mode.

option(FORCESYNC_FUZZ "Build libFuzzer executables (clang++ only) instead of corpus replays" OFF)

set(FORCESYNC_FUZZ_LIBRARIES "")
foreach(lib forcesync_hardware_can forcesync_hardware_canopen forcesync_hardware_epos2
            forcesync_hardware_netft forcesync_hardware_emulator)
  if(TARGET ${lib})
    list(APPEND FORCESYNC_FUZZ_LIBRARIES ${lib})
  endif()
endforeach()

# Per-target extra libraries (the target is skipped until they exist).
set(fuzz_libraries_sdo_response forcesync_hardware_canopen)
set(fuzz_libraries_emcy forcesync_hardware_canopen)
# The YAML config loader and the --set parser (study/, with diagrams/ for the config tables).
set(fuzz_libraries_config_loader forcesync_study forcesync_diagrams)
# The live server's client-message parser (live/client_message.cc: nlohmann_json only).
set(fuzz_libraries_client_message forcesync_live)
# e.g. set(fuzz_libraries_yaml_config forcesync_study)

# In the clang fuzz build a target may instead be built from the sources it uses (listed here),
# instrumented, without its libraries: forcesync_study and forcesync_diagrams link
# forcesync_plants, whose Simbody translation unit does not compile with clang 14 in C++20
# (Simbody 3.7's MultibodyGraphMaker.h declares std::vector members of incomplete types,
# simbody/simbody#766; gcc accepts it). The list is what the replay executable pulls from the
# libraries (ld --print-map); a missing source is an undefined symbol at link time.
set(fuzz_sources_config_loader
    config/config_request.cc config/interval.cc config/renamed_keys.cc config/value_text.cc
    config/yaml_config_reader.cc control/adaptive_estimator.cc control/built_in_laws.cc
    control/intention_law_options.cc control/intention_law_registry.cc control/law_parameters.cc
    control/learning_estimator.cc control/rbf_estimator.cc control/two_link_geometry.cc
    control/two_link_kinematics.cc diagrams/arm_config.cc diagrams/loop_keys.cc
    diagrams/loop_settings.cc diagrams/rig_config.cc diagrams/scenario.cc diagrams/wrist_config.cc
    systems/framework/context.cc systems/framework/diagram.cc systems/framework/diagram_builder.cc
    systems/framework/flat_system.cc systems/framework/framework_error.cc
    systems/framework/leaf_system.cc systems/framework/state_names.cc systems/framework/system.cc
    systems/simulation/cvode_integrator.cc systems/simulation/dopri5_integrator.cc
    systems/simulation/integrator.cc systems/simulation/rk4_integrator.cc
    plants/epos2_current_regulator.cc plants/epos2_motion_regulator.cc plants/geared_motor.cc
    plants/two_link_arm_parameters.cc study/config_loader.cc study/run_budget.cc)
set(fuzz_sources_client_message live/client_message.cc live/live_channel.cc)
set(fuzz_packages_client_message nlohmann_json::nlohmann_json)
set(fuzz_packages_config_loader Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
    SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
    SUNDIALS::sunlinsoldense_shared SUNDIALS::sunnonlinsolfixedpoint_shared)

if(FORCESYNC_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FORCESYNC_FUZZ=ON needs clang++ (libFuzzer); configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-14, or run scripts/fuzz.sh")
endif()

set(fuzz_instrumentation -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer -g)
set(fuzz_instrumented "")

file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
set(fuzz_names "")
foreach(src ${fuzz_sources})
  get_filename_component(file ${src} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${file})
  set(libraries ${FORCESYNC_FUZZ_LIBRARIES} ${fuzz_libraries_${name}})
  set(missing "")
  foreach(lib ${fuzz_libraries_${name}})
    if(NOT TARGET ${lib})
      list(APPEND missing ${lib})
    endif()
  endforeach()
  if(missing)
    message(STATUS "fuzz: skipping ${name} (needs ${missing}, not built yet)")
    continue()
  endif()
  list(REMOVE_DUPLICATES libraries)
  list(APPEND fuzz_names ${name})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})

  if(FORCESYNC_FUZZ AND DEFINED fuzz_sources_${name})
    set(sources "")
    foreach(source ${fuzz_sources_${name}})
      list(APPEND sources ${PROJECT_SOURCE_DIR}/${source})
    endforeach()
    add_executable(${name}_fuzz ${src} ${sources})
    target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
    target_include_directories(${name}_fuzz SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
    target_compile_options(${name}_fuzz PRIVATE ${FORCESYNC_WARNINGS} -fsanitize=fuzzer,address,undefined
                                                -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name}_fuzz PRIVATE ${FORCESYNC_FUZZ_LIBRARIES} ${fuzz_packages_${name}})
  elseif(FORCESYNC_FUZZ)
    add_executable(${name}_fuzz ${src})
    target_compile_options(${name}_fuzz PRIVATE ${FORCESYNC_WARNINGS} -fsanitize=fuzzer,address,undefined
                                                -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name}_fuzz PRIVATE ${libraries})
    foreach(lib ${libraries})
      if(NOT lib IN_LIST fuzz_instrumented)
        target_compile_options(${lib} PRIVATE ${fuzz_instrumentation})
        list(APPEND fuzz_instrumented ${lib})
      endif()
    endforeach()
  else()
    add_executable(fuzz_replay_${name} ${src} replay_main.cc)
    target_compile_options(fuzz_replay_${name} PRIVATE ${FORCESYNC_WARNINGS})
    target_link_libraries(fuzz_replay_${name} PRIVATE ${libraries})
    if(FORCESYNC_BUILD_TESTS)
      if(IS_DIRECTORY ${corpus})
        add_test(NAME fuzz_corpus_${name} COMMAND fuzz_replay_${name} ${corpus})
        set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS fuzz-corpus TIMEOUT 300)
      else()
        message(WARNING "fuzz: ${name} has no corpus directory fuzz/corpus/${name}/; add seeds")
      endif()
    endif()
  endif()
endforeach()

if(FORCESYNC_FUZZ)
  add_custom_target(fuzz_targets)
  foreach(name ${fuzz_names})
    add_dependencies(fuzz_targets ${name}_fuzz)
  endforeach()
  # For scripts/fuzz.sh: the targets this configuration built, one per line.
  list(JOIN fuzz_names "\n" fuzz_list)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${fuzz_list}\n")
elseif(FORCESYNC_BUILD_TESTS)
  # The real fuzzers, bounded (scripts/fuzz.sh: 20 s per target, two at a time), in a clang build
  # directory of their own inside this one.
  add_test(NAME fuzz COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh 20)
  set_tests_properties(fuzz PROPERTIES LABELS fuzz TIMEOUT 900
                       ENVIRONMENT "FORCESYNC_FUZZ_BUILD_DIR=${CMAKE_BINARY_DIR}/fuzz-build")
endif()
