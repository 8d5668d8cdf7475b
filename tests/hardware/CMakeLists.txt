# Tests of hardware/: one folder per library, mirroring the tree.
foreach(sub can canopen epos2 netft safety realtime world rig)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
