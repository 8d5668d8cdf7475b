# forcesync_live: the Foxglove WebSocket server (Boost.Beast, in live/foxglove_server.cc only: the
# rest of the build never includes Beast), the queue between a run and it, and LiveSink, through
# which any tick loop publishes. Depends on the framework and the simulation library only.
forcesync_library(forcesync_live DEPS forcesync_simulation forcesync_framework
                  PRIVATE_DEPS nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(forcesync_live SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})

# The page's charting library (uPlot) from npm, installed by the build into the build directory
# (npm ci from the committed lock file; nothing from node_modules is in the source tree), beside
# copies of the page's own files: the server serves this folder.
find_program(FORCESYNC_NPM npm REQUIRED)
set(page_source ${CMAKE_CURRENT_SOURCE_DIR}/page)
set(page_out ${CMAKE_CURRENT_BINARY_DIR}/page)
set(page_stamp ${page_out}/node_modules/uplot/dist/uPlot.iife.min.js)
file(MAKE_DIRECTORY ${page_out})
add_custom_command(OUTPUT ${page_stamp}
  COMMAND ${CMAKE_COMMAND} -E copy ${page_source}/package.json ${page_source}/package-lock.json
          ${page_out}
  COMMAND ${FORCESYNC_NPM} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${page_stamp}
  WORKING_DIRECTORY ${page_out}
  DEPENDS ${page_source}/package.json ${page_source}/package-lock.json
  COMMENT "live page: npm ci (uPlot) into ${page_out}")
set(page_files "")
foreach(file index.html app.js)
  add_custom_command(OUTPUT ${page_out}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${page_source}/${file} ${page_out}/${file}
    DEPENDS ${page_source}/${file})
  list(APPEND page_files ${page_out}/${file})
endforeach()
add_custom_target(forcesync_live_page ALL DEPENDS ${page_stamp} ${page_files})
add_dependencies(forcesync_live forcesync_live_page)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/foxglove_server.cc PROPERTIES
  COMPILE_DEFINITIONS "FORCESYNC_LIVE_PAGE_DIR=\"${page_out}\"")
