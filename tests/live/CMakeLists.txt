forcesync_test(live_tests DEPS forcesync_live forcesync_primitives forcesync_simulation
               forcesync_test_support nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(live_tests SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})

# The program the node and Chromium tests run: a sampled loop served live (tests/live/live_loop.cc).
add_executable(live_loop live_loop.cc)
target_compile_options(live_loop PRIVATE ${FORCESYNC_WARNINGS})
target_link_libraries(live_loop PRIVATE forcesync_live forcesync_primitives forcesync_simulation)

# The node clients: the Foxglove protocol's own client (@foxglove/ws-protocol, with ws) and
# playwright-core driving Debian's Chromium, installed by the build from the committed lock file
# into the build directory.
find_program(FORCESYNC_NODE node REQUIRED)
set(node_out ${CMAKE_CURRENT_BINARY_DIR}/node)
set(node_stamp ${node_out}/node_modules/.forcesync-installed)
file(MAKE_DIRECTORY ${node_out})
add_custom_command(OUTPUT ${node_stamp}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${node_out}
  COMMAND ${FORCESYNC_NPM} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${node_stamp}
  WORKING_DIRECTORY ${node_out}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "live tests: npm ci (@foxglove/ws-protocol, ws, playwright-core) into ${node_out}")
add_custom_target(live_node_modules ALL DEPENDS ${node_stamp})
add_dependencies(live_loop live_node_modules)

set(node_env "NODE_PATH=${node_out}/node_modules" "LIVE_LOOP=$<TARGET_FILE:live_loop>"
             "FORCESYNC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME live_foxglove_client
         COMMAND ${FORCESYNC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/foxglove_client_test.cjs
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(live_foxglove_client PROPERTIES LABELS "live" TIMEOUT 120
                     ENVIRONMENT "${node_env}")
find_program(FORCESYNC_CHROMIUM chromium)
if(FORCESYNC_CHROMIUM)
  add_test(NAME live_page_chromium
           COMMAND ${FORCESYNC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/page_chromium_test.cjs
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(live_page_chromium PROPERTIES LABELS "live;slow" TIMEOUT 180
                       ENVIRONMENT "${node_env};CHROMIUM=${FORCESYNC_CHROMIUM}")
else()
  message(WARNING "live: chromium not found (apt-get install chromium): the page test is not run")
endif()

# The forcesync commands served live (tests/live/live_common.cjs): `simulate --live` paced at real
# time, and `hardware --live --live-tune` against `emulate --live` (two 1 kHz loops for ≈ 11 s:
# run alone).
if(TARGET forcesync)
  set(command_env ${node_env} "FORCESYNC=$<TARGET_FILE:forcesync>")
  add_test(NAME live_simulate_client
           COMMAND ${FORCESYNC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/simulate_live_test.cjs
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(live_simulate_client PROPERTIES LABELS "live" TIMEOUT 120
                       ENVIRONMENT "${command_env}")
  add_test(NAME live_hardware_client
           COMMAND ${FORCESYNC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/hardware_live_test.cjs
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(live_hardware_client PROPERTIES LABELS "live" TIMEOUT 240
                       RUN_SERIAL TRUE ENVIRONMENT "${command_env}")
endif()
