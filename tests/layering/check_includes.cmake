# The dependency rules of DESIGN.md for the hardware and emulation libraries, checked on the
# sources' #include lines (run by ctest as HardwareEmulationLayering):
#   config/                             the key system, at the bottom: config/ only
#   hardware/{can,canopen,epos2,netft}  the stand-alone drivers: only hardware/ (no emulator code)
#   hardware/*                          nothing of emulation/, diagrams/, plants/, control/,
#                                       systems/simulation, study/, apps/
#   emulation/devices                   the device emulators: hardware/ and emulation/devices/ only
#   diagrams/, plants/                  no hardware/ (but the drive-mode vocabulary, the header-only
#                                       hardware/epos2/epos2_mode.h), no emulation/
# and no file of an emulator (or of the physics behind one) under hardware/.
# Usage: cmake -DROOT=<source dir> -P check_includes.cmake
if(NOT ROOT)
  message(FATAL_ERROR "check_includes.cmake: -DROOT=<source dir> is required")
endif()

set(violations "")
# check(<glob relative to ROOT> <regex an include must match> <what is allowed>)
function(check pattern allowed what)
  file(GLOB_RECURSE files RELATIVE ${ROOT} ${ROOT}/${pattern}/*.h ${ROOT}/${pattern}/*.cc)
  foreach(file ${files})
    file(STRINGS ${ROOT}/${file} includes REGEX "^#include \"")
    foreach(line ${includes})
      string(REGEX REPLACE "^#include \"([^\"]*)\".*" "\\1" header "${line}")
      if(NOT header MATCHES "${allowed}")
        list(APPEND violations "${file} includes ${header}: ${pattern} may include ${what} only")
      endif()
    endforeach()
  endforeach()
  set(violations ${violations} PARENT_SCOPE)
endfunction()

check(config "^config/" "config/")
foreach(driver can canopen epos2 netft)
  check(hardware/${driver} "^hardware/(can|canopen|epos2|netft)/" "the drivers (hardware/can, canopen, epos2, netft)")
endforeach()
check(hardware "^(hardware|systems/framework|config)/" "hardware/, systems/framework/ and config/")
check(emulation/devices "^(hardware|emulation/devices|config)/" "hardware/, emulation/devices/ and config/")
check(diagrams "^((diagrams|control|plants|analysis|systems|config)/|hardware/epos2/epos2_mode\\.h$)" "diagrams/, control/, plants/, analysis/, systems/, config/ and hardware/epos2/epos2_mode.h")
check(plants "^((plants|control|systems|config)/|hardware/epos2/epos2_mode\\.h$)" "plants/, control/, systems/, config/ and hardware/epos2/epos2_mode.h")

# No emulator in the drivers' libraries: the emulators of the devices (and the physics behind
# them) are emulation/devices'.
file(GLOB_RECURSE emulators RELATIVE ${ROOT} ${ROOT}/hardware/*emulator* ${ROOT}/hardware/*physics*)
foreach(file ${emulators})
  list(APPEND violations "${file}: emulator code belongs in emulation/devices/, not hardware/")
endforeach()

list(LENGTH violations count)
if(count GREATER 0)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "layering: ${count} include(s) against the dependency rules:\n  ${text}")
endif()
message(STATUS "layering: the hardware drivers, the device emulators and diagrams/ keep their dependency rules")
