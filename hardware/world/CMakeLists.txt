# hardware/world: the robot's side of a joint controller's boundary as framework blocks — the EPOS2
# joint and the Net F/T sensor mapped to the joint axis, with their tare — with the ports of the
# simulated wrist and arm worlds. Depends on the framework (not the simulator) and on
# hardware/epos2, netft (never on plants/: the arm's forward kinematics is its own).
forcesync_library(forcesync_hardware_world DEPS forcesync_framework forcesync_hardware_epos2
  forcesync_hardware_netft)
