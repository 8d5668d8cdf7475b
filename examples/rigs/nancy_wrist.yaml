# The rig file of the paper's experiment (Li & Ge, Section 5.2): the left wrist of the robot
# "Nancy", a maxon EPOS2 70/10 on CANopen closing the joint's position loop, an ATI mini-40 behind
# a Net F/T box at the wrist. `forcesync hardware --config examples/rigs/nancy_wrist.yaml
# --scenario point-to-point --controller adaptive --out out/nancy` (docs/running_on_the_robot.md
# explains every key; `forcesync hardware --list-keys` lists them with their defaults).
#
# Values marked MEASURE are not in the paper: they are this file's placeholders (of the order of
# the simulated wrist's, docs/wrist_experiment.md §4) and must be replaced by the robot's own
# before the first run. Values marked CHECK follow from how the robot is built and wired.

# ---------------------------------------------------------------- the controller (as `simulate --rig wrist`)
drive:
  mode: position            # the paper's: the EPOS2 closes the position loop
controller:
  period: 0.001             # 1 kHz, the paper's rate
impedance:                  # the paper's impedance model
  m_d: 0.01
  c_d: 0.8
  g_d: 0
adaptive:
  gamma: 0.06               # point to point
learning:
  gamma: 0.36               # periodic
intention:
  period: 12.6              # the periodic task's period T of (20)
nn:
  bases: 10                 # p
  gamma: 0.01
shaper:
  omega: 25

# ---------------------------------------------------------------- the CAN bus and the master
can:
  uri: slcan:/dev/ttyACM0?bitrate=1000000   # CHECK: the USB-CAN adapter (or socketcan:can0)
  master_node_id: 127
  master_heartbeat_period: 0.01             # s; the drive faults when it stops (epos2.master_heartbeat_timeout)
  sdo_timeout: 0.2

# ---------------------------------------------------------------- the EPOS2 70/10
epos2:
  node_id: 1                        # CHECK: the drive's DIP switches
  encoder_lines: 500                # MEASURE: lines per motor revolution (0x2210:01 in EPOS Studio)
  gear_ratio: 50                    # MEASURE: motor turns per joint turn (gearhead x cable-pulley)
  torque_constant: 0.0259           # MEASURE: the motor's k_t [N m/A] (data sheet)
  gear_efficiency: 0.8              # MEASURE
  invert_direction: false           # CHECK: true if a positive joint angle turns the motor negative
  continuous_current_limit: 3.0     # A, MEASURE: the motor's continuous current (<= 10 A on the 70/10)
  output_current_limit: 6.0         # A, <= 2 x continuous
  max_following_error: 0.05         # rad: the drive faults (0x8611) beyond it
  max_velocity: 3.0                 # rad/s at the joint
  quick_stop_deceleration: 30       # rad/s^2: the quick stop's ramp (0x6085)
  heartbeat_period: 0.01            # s (0x1017)
  heartbeat_timeout: 0.05           # s: we call the drive lost after this
  master_heartbeat_timeout: 0.05    # s (0x1016): the drive faults after this without us

# ---------------------------------------------------------------- the ATI Net F/T with the mini-40
netft:
  address: 192.168.1.1              # CHECK: the box's address (ATI's default)
  port: 49152
  counts_per_force: 1000000         # CHECK: the box's web page ("Counts per Force", in N)
  counts_per_torque: 1000000        # CHECK: "Counts per Torque", in N m
sensor_to_joint:                    # tau = sign * e_axis . (T + r x F), r = lever_arm * e_lever_direction
  axis: z                           # CHECK: the sensor axis along the wrist's axis
  sign: -1                          # CHECK with docs/running_on_the_robot.md §3, "Sign"
  lever_arm: 0.0                    # m: the sensor sits on the wrist's axis
  lever_direction: x
tare:
  duration: 0.5                     # s, the joint held still, nobody touching the handle
  max_force: 5.0                    # N: a larger offset means a load on the handle
  max_torque: 0.3                   # N m
  max_spread: 1.0
  max_velocity: 0.01                # rad/s

# ---------------------------------------------------------------- the safety supervisor
limits:
  angle_min: -0.35                  # rad (-20 deg): the task spans -5 .. 25 deg
  angle_max: 0.61                   # rad (35 deg)
  velocity: 2.0                     # rad/s (the task peaks at ~0.8)
  braking_deceleration: 30          # rad/s^2, <= epos2.quick_stop_deceleration
  current: 5.5                      # A
  contact_force: 140                # N: ISO/TS 15066, hands and fingers, quasi-static (the default)
  contact_lever_arm: 0.05           # m, MEASURE: the closest the hand gets to the wrist's axis
  # external_torque: unset = contact_force x contact_lever_arm = 7 N m
  setpoint_rate: 2.0                # rad/s: the position setpoint may move this fast
  sensor_age: 0.005                 # s
  drive_feedback_age: 0.01          # s
  deadline_misses: 3

# ---------------------------------------------------------------- real time, start, stop
realtime:
  pacing: clock
  priority: 80                      # SCHED_FIFO
  cpu: 1                            # keep the loop on one core (isolcpus=1 on the host helps)
  lock_memory: true
  require: true                     # on the robot: refuse to run without them
start:
  approach_speed: 0.1               # rad/s to the scenario's start angle
stop:
  ramp: 0.3                         # s: Ctrl-C ramps the setpoint to hold, then disables
