# hardware/rig: one joint of the robot in the loop — the EPOS2 and the Net F/T opened from a rig
# configuration, the pre-flight check, the tare, the real-time control loop with the safety
# supervisor in the command path, the controlled and the quick stop. Depends on the framework (a
# loop diagram is ticked), never on the simulator.
forcesync_library(forcesync_hardware_rig DEPS forcesync_hardware_world forcesync_hardware_safety
  forcesync_hardware_realtime forcesync_hardware_epos2 forcesync_hardware_netft
  forcesync_hardware_can forcesync_framework forcesync_config)
