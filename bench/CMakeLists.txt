# Google Benchmark programs: every bench/*_bench.cc is one executable.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${FORCESYNC_WARNINGS})
  target_link_libraries(${name} PRIVATE forcesync_rigs forcesync_live forcesync_fused_reference
                        benchmark::benchmark)
  target_include_directories(${name} SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
endforeach()
add_subdirectory(reference)
