# The forcesync command-line tool: every apps/forcesync/*.cc (docs/cli.md).
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/forcesync/*.cc)
if(app_sources)
  add_executable(forcesync ${app_sources})
  target_compile_options(forcesync PRIVATE ${FORCESYNC_WARNINGS})
  target_compile_definitions(forcesync PRIVATE FORCESYNC_VERSION="${PROJECT_VERSION}")
  target_link_libraries(forcesync PRIVATE forcesync_rigs CLI11::CLI11)
endif()
# docs/cli.md's key tables come from `forcesync keys --markdown` (a test checks they agree):
# `cmake --build build --target update_cli_docs` regenerates them.
if(TARGET forcesync)
  add_custom_target(update_cli_docs
    COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/update_cli_docs.sh $<TARGET_FILE:forcesync>
    DEPENDS forcesync
    COMMENT "Regenerating the key tables of docs/cli.md"
    VERBATIM)
endif()
