# hardware/: the robot's protocols (CAN transports, CANopen, the EPOS2 drive, the ATI Net F/T sensor)
# and the robot in the loop (world, real time, safety, rig). A library a robot integrator can use on
# its own: nothing here depends on the simulator (systems/simulation), the plants or the diagrams,
# and no emulator code is here — the emulators of the drive and the sensor are emulation/devices/
# (forcesync_emulation_devices), which depends on these drivers, not the other way round.
foreach(sub can canopen epos2 netft safety realtime world rig)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
