# The hand-fused reference loop of the paper's Section 5.1 (docs/controller_recipe.md): a plain
# library the framework's diagrams are checked and timed against, and its command-line driver.
add_library(forcesync_fused_reference STATIC ${CMAKE_CURRENT_SOURCE_DIR}/fused_reference.cc)
target_include_directories(forcesync_fused_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(forcesync_fused_reference PRIVATE ${FORCESYNC_WARNINGS})
target_link_libraries(forcesync_fused_reference PUBLIC Eigen3::Eigen)

add_executable(fused_reference ${CMAKE_CURRENT_SOURCE_DIR}/fused_reference_main.cc)
target_compile_options(fused_reference PRIVATE ${FORCESYNC_WARNINGS})
target_link_libraries(fused_reference PRIVATE forcesync_fused_reference)
