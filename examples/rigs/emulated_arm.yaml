# The rig file for the arm's emulator (`forcesync emulate --rig arm`, docs/rig_emulator.md "The
# arm"): the paper's two-link arm (Section 5.1) played by the simulated world of `forcesync
# simulate --rig arm`, two EPOS2 nodes on one CAN bus and the Net F/T at the hand, reached over
# loopback. First start the emulator, e.g.
#
#   forcesync emulate --rig arm --can slcan:pty --netft 127.0.0.1:0 --set world.start_delay=0 \
#       --set run.scenario=point-to-point
#
# (its simulated human follows run.scenario: give it the hardware run's), which prints its
# endpoints ("slcan: /dev/pts/7", "netft: 127.0.0.1:40123", "ready"), then run
#
#   forcesync hardware --rig arm --config examples/rigs/emulated_arm.yaml \
#       --set can.uri=slcan:/dev/pts/7?bitrate=1000000 --set netft.port=40123 \
#       --scenario point-to-point --controller adaptive --out out/emulated_arm
#
# (over cannelloni: `--can cannelloni:127.0.0.1:20001?local=20000` on the emulator and
# `--set can.uri=cannelloni:127.0.0.1:20000?local=20001&batch=on` here). The values below are the
# emulator's defaults: change one side, change the other. Limits are generous where this machine's
# load would otherwise trip them (a shared 2-core host can deschedule either process for tens of
# milliseconds); on the robot, use examples/rigs/two_joint_arm.yaml's markings.

# ---------------------------------------------------------------- the controller (as `simulate --rig arm`)
controller:
  period: 0.001
robust:                             # the combination docs/stability_analysis.md chose ("The learning
  boundary_layer: 0.05              # case for 600 s"): on the emulated robot the paper's leak-free
  inner_sigma: 0.1                  # inner loop (7) drifts on the drives' quantised measurements
                                    # (periodic/learning: Y^_1 4x the simulation's by 15 s, then the
                                    # joints ring at the current limit, measured); give `simulate`
                                    # the same two keys to compare (docs/running_on_the_robot.md §9)

# ---------------------------------------------------------------- the CAN bus (set from what the emulator printed)
can:
  uri: slcan:/dev/pts/0?bitrate=1000000
  master_node_id: 127
  master_heartbeat_period: 0.01
  sdo_timeout: 1.0                  # the emulator shares the host with the master

# ---------------------------------------------------------------- the two emulated EPOS2 (the emulator's jointJ.*)
joints:
  mode: current                     # the inner loop's joint torques as motor currents (-3)
joint1:
  epos2:
    node_id: 1                      # emulator: joint1.node_id
    encoder_lines: 500              # emulator: jointJ.encoder_lines
    gear_ratio: 50                  # emulator: jointJ.gear_ratio
    torque_constant: 0.0259         # emulator: jointJ.torque_constant
    gear_efficiency: 0.8            # emulator: jointJ.efficiency
    invert_direction: false         # emulator: jointJ.invert_direction
    continuous_current_limit: 6.0   # A (emulator: jointJ.current_limit)
    output_current_limit: 10.0      # A
    max_following_error: 0.2        # rad
    max_velocity: 5.0               # rad/s
    quick_stop_deceleration: 30     # rad/s^2
    heartbeat_period: 0.01
    heartbeat_timeout: 0.5          # generous: a loaded host delays the emulator's heartbeat
    master_heartbeat_timeout: 0.5
    status_every_n_syncs: 2         # the PDO layout of hardware_canopen.md: 58.6 % bus load
    state_transition_timeout: 3.0
    boot_timeout: 5.0
  limits:
    angle_min: -1.8                 # rad; the start pose is arm.q1 = -pi/3
    angle_max: -0.2
    velocity: 3.0
    braking_deceleration: 30
    current: 8.0
    setpoint_rate: 20000            # A/s: the inner loop's torque may step
    drive_feedback_age: 0.2         # s (the robot: 0.02)
joint2:
  epos2:
    node_id: 2                      # emulator: joint2.node_id
    encoder_lines: 500              # emulator: jointJ.encoder_lines
    gear_ratio: 50                  # emulator: jointJ.gear_ratio
    torque_constant: 0.0259         # emulator: jointJ.torque_constant
    gear_efficiency: 0.8            # emulator: jointJ.efficiency
    invert_direction: false         # emulator: jointJ.invert_direction
    continuous_current_limit: 6.0   # A (emulator: jointJ.current_limit)
    output_current_limit: 10.0      # A
    max_following_error: 0.2        # rad
    max_velocity: 5.0               # rad/s
    quick_stop_deceleration: 30     # rad/s^2
    heartbeat_period: 0.01
    heartbeat_timeout: 0.5          # generous: a loaded host delays the emulator's heartbeat
    master_heartbeat_timeout: 0.5
    status_every_n_syncs: 2         # the PDO layout of hardware_canopen.md: 58.6 % bus load
    state_transition_timeout: 3.0
    boot_timeout: 5.0
  limits:
    angle_min: 0.6                  # rad; the start pose is arm.q2 = 2 pi/3
    angle_max: 3.0
    velocity: 3.0
    braking_deceleration: 30
    current: 8.0
    setpoint_rate: 20000
    drive_feedback_age: 0.2

# ---------------------------------------------------------------- the emulated Net F/T at the hand
netft:
  address: 127.0.0.1
  port: 49152                       # set from what the emulator printed
  counts_per_force: 1000000         # emulator: netft.counts_per_force
  counts_per_torque: 1000000        # emulator: netft.counts_per_torque
  start_timeout: 1.0
sensor_to_hand:                     # the emulator's netft.frame = link2: F_x along the last link
  in_plane: xy
  mounting_angle: 0.0
  sign: -1                          # the box reads the force the hand applies to the arm
tare:
  when: disabled                    # before enabling: the emulator's world starts at the enable
  duration: 0.3
  min_samples: 100
  max_force: 5.0
  max_torque: 0.3
  max_spread: 0.5
  max_velocity: 0.05

# ---------------------------------------------------------------- the arm's own limits
workspace:                          # the hand's region [m]; it starts at (0.2, 0)
  x_min: 0.0
  x_max: 0.38
  y_min: -0.1
  y_max: 0.1
limits:
  contact_force: 140                # ISO/TS 15066, hands and fingers, quasi-static
  sensor_age: 0.2                   # s: generous for a shared host (the robot: 0.005)
  deadline_misses: 100              # a shared host misses deadlines in bursts (the robot: 3)

# ---------------------------------------------------------------- real time, start, stop
realtime:
  pacing: clock
  priority: 80
  cpu: 1
  lock_memory: true
  require: false
start:
  tolerance: 0.0175                 # rad: current mode does not move the joints to the start pose
stop:
  ramp: 0.2
