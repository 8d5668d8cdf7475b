# Every examples/*.cc is a program of its own.
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${example_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${FORCESYNC_WARNINGS})
  target_link_libraries(${name} PRIVATE forcesync_rigs)  # examples build whole loops of the rigs
endforeach()
