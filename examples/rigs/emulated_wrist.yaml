# The rig file for the rig emulator (`forcesync emulate --rig wrist`, docs/rig_emulator.md):
# the wrist of the paper's experiment played by the simulated world of `forcesync simulate --rig
# wrist`, reached over loopback. First start the emulator, e.g.
#
#   forcesync emulate --rig wrist --can slcan:pty --netft 127.0.0.1:0 --set world.start_delay=0 \
#       --set run.scenario=point-to-point
#
# (its simulated human follows run.scenario: give it the hardware run's), which prints its
# endpoints ("slcan: /dev/pts/7", "netft: 127.0.0.1:40123", "ready"), then run
#
#   forcesync hardware --config examples/rigs/emulated_wrist.yaml \
#       --set can.uri=slcan:/dev/pts/7?bitrate=1000000 --set netft.port=40123 \
#       --scenario point-to-point --controller adaptive --out out/emulated
#
# (over cannelloni: `--can cannelloni:127.0.0.1:20001?local=20000` on the emulator and
# `--set can.uri=cannelloni:127.0.0.1:20000?local=20001&batch=on` here). The values below are the
# emulator's defaults: change one side, change the other. Limits are generous where this machine's
# load would otherwise trip them (a shared 2-core host can deschedule either process for tens of
# milliseconds); on the robot, use examples/rigs/nancy_wrist.yaml's.

# ---------------------------------------------------------------- the controller (as `simulate --rig wrist`)
drive:
  mode: position
controller:
  period: 0.001

# ---------------------------------------------------------------- the CAN bus (set from what the emulator printed)
can:
  uri: slcan:/dev/pts/0?bitrate=1000000
  master_node_id: 127
  master_heartbeat_period: 0.01
  sdo_timeout: 1.0                  # the emulator shares the host with the master

# ---------------------------------------------------------------- the emulated EPOS2: its units are the simulated motor's
epos2:
  node_id: 1                        # emulator: epos2.node_id
  encoder_lines: 500                # emulator: epos2.encoder_lines
  gear_ratio: 50                    # emulator: motor.N
  torque_constant: 0.0259           # emulator: motor.k_t
  gear_efficiency: 0.8              # emulator: motor.efficiency
  invert_direction: false           # emulator: epos2.invert_direction
  continuous_current_limit: 6.0     # A
  output_current_limit: 10.0        # A
  max_following_error: 0.2          # rad
  max_velocity: 5.0                 # rad/s
  quick_stop_deceleration: 30       # rad/s^2
  heartbeat_period: 0.01
  heartbeat_timeout: 0.5            # generous: a loaded host delays the emulator's heartbeat
  master_heartbeat_timeout: 0.5
  state_transition_timeout: 3.0
  boot_timeout: 5.0

# ---------------------------------------------------------------- the emulated Net F/T
netft:
  address: 127.0.0.1
  port: 49152                       # set from what the emulator printed
  counts_per_force: 1000000         # emulator: netft.counts_per_force
  counts_per_torque: 1000000        # emulator: netft.counts_per_torque
  start_timeout: 1.0
sensor_to_joint:                    # the emulator's netft.axis = tz, netft.sign = +1: T_z = -tau
  axis: z
  sign: -1
  lever_arm: 0.0
tare:
  when: disabled                    # before enabling: the emulator's world starts at the enable,
                                    # so the controller's t = 0 follows it within a few ms
  duration: 0.3
  min_samples: 100
  max_force: 5.0
  max_torque: 0.3
  max_spread: 0.5
  max_velocity: 0.05

# ---------------------------------------------------------------- the safety supervisor
limits:
  angle_min: -0.6
  angle_max: 0.9
  velocity: 3.0
  braking_deceleration: 30
  current: 8.0
  contact_force: 140                # ISO/TS 15066, hands and fingers, quasi-static
  contact_lever_arm: 0.05           # -> 7 N m
  setpoint_rate: 3.0                # rad/s
  sensor_age: 0.2                   # s: generous for a shared host, whose scheduler can hold
                                    # the emulator back for 50 ms and more (the robot: 0.005)
  drive_feedback_age: 0.2           # s (the robot: 0.02)
  deadline_misses: 100              # a shared host misses deadlines in bursts (the robot: 3)

# ---------------------------------------------------------------- real time, start, stop
realtime:
  pacing: clock
  priority: 80                      # SCHED_FIFO: the loop preempts the host's other work
  cpu: 1                            # on one core; the emulator (default scheduler) uses the other
  lock_memory: true
  require: false
start:
  approach_speed: 0.2
stop:
  ramp: 0.2
