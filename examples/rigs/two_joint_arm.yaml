# A template rig file for a real two-joint arm: the paper's two-link arm (Li & Ge, Section 5.1)
# built as a robot. It moves in a horizontal plane (no gravity about the joints), each joint
# driven by a maxon EPOS2 70/10 in current mode (-3) on one CANopen bus, an ATI Net F/T at the
# hand with the handle on the sensor's tool side.
#   `forcesync hardware --rig arm --config examples/rigs/two_joint_arm.yaml --dry-run --out out/dry`,
# then `... --scenario point-to-point --controller adaptive --out out/arm`
# (docs/running_on_the_robot.md §9 explains every key; `forcesync hardware --rig arm --list-keys`
# lists them with their defaults). examples/rigs/emulated_arm.yaml has the same keys, for the
# emulator.
#
# The paper's arm is a simulation: it gives the controller and the geometry (l1 = l2 = 0.2 m, the
# start pose q1 = -pi/3, q2 = 2 pi/3, the hand at (0.2, 0) m), nothing about motors, drives or
# the sensor. Values marked MEASURE are this file's placeholders (the drive train is the wrist's,
# examples/rigs/nancy_wrist.yaml; the limits are of the order of what `forcesync simulate --rig
# arm` needs) and must be replaced by the robot's own before the first run. Values marked CHECK
# follow from how the robot is built and wired. The workspace and the joint limits below are
# computed for l1 = l2 = 0.2 m: change the link lengths, compute them again.

# ---------------------------------------------------------------- the controller (as `simulate --rig arm`)
# The link lengths are the controller's model, not robot keys: the inverse kinematics, the hand's
# position and velocity X = phi(q), J(q) q_dot from the joints' angles, and the workspace check all
# use arm.l1, arm.l2. arm.q1, arm.q2 are the start pose: in current mode the rig does not move the
# joints there (each must already be within start.tolerance of it); in position mode it approaches
# it. arm.m1 .. arm.I2 are not used by the controller (the inner loop (7) estimates the dynamics)
# but by the predicted stability margin's model of the loop: not set here (the paper's defaults);
# set them to the robot's for a margin about the robot.
controller:
  period: 0.001             # 1 kHz
arm:
  l1: 0.2                   # m, MEASURE: joint 1's axis to joint 2's axis
  l2: 0.2                   # m, MEASURE: joint 2's axis to the hand's point (the handle, on the sensor's axis)
  q1: -1.0471975512         # rad (-60 deg): the paper's start pose, the hand at (0.2, 0) m
  q2: 2.09439510239         # rad (120 deg); keep it away from q2 = 0 (the arm stretched: singular)
ik:
  kind: closed-form
impedance:                  # the paper's Section 5.1 (a simulation: tune on `simulate --rig arm` first)
  m_d: 1.5
  c_d: 150
  g_d: 0
adaptive:
  gamma: 0.01               # point to point, law (18)
learning:
  gamma: 0.01               # periodic, law (20)
intention:
  omega: 1.57079632679      # rad/s: the periodic task's period T = 4 s, the learning law's memory
nn:
  gamma: 0.01               # arbitrary, law (21)
inner:                      # the adaptive inner loop (6)-(8): K = diag(5, 7.5), Gamma = 0.5 I
  alpha: 1
  K1: 5
  K2: 7.5
  Gamma1: 0.5
  Gamma2: 0.5
  Gamma3: 0.5
shaper:
  omega: 25
robust:                     # docs/stability_analysis.md's chosen combination: the paper's laws
  boundary_layer: 0.05      # leave the leak-free inner loop (7) to drift on the drives' quantised
  inner_sigma: 0.1          # angles and velocities (measured against the emulator: docs/
                            # running_on_the_robot.md §9); 0 and 0 are the paper's laws exactly

# ---------------------------------------------------------------- the CAN bus and the master
can:
  uri: slcan:/dev/ttyACM0?bitrate=1000000   # CHECK: the USB-CAN adapter (or socketcan:can0)
  master_node_id: 127                       # neither drive may have it
  master_heartbeat_period: 0.01             # s; each drive faults when it stops (jointJ.epos2.master_heartbeat_timeout)
  sdo_timeout: 0.2

# ---------------------------------------------------------------- the two EPOS2 70/10
joints:
  mode: current             # the paper's arm: the inner loop's joint torques as motor currents,
                            # i = tau / (eta N k_t); position: drives that close their own loops
joint1:                     # the shoulder
  epos2:
    node_id: 1                      # CHECK: this drive's DIP switches (distinct from joint 2's, not 127)
    encoder_lines: 500              # MEASURE: lines per motor revolution (0x2210:01 in EPOS Studio)
    gear_ratio: 50                  # MEASURE: motor turns per joint turn (the whole transmission)
    torque_constant: 0.0259         # MEASURE: the motor's k_t [N m/A] (data sheet)
    gear_efficiency: 0.8            # MEASURE: eta; the current is tau / (eta N k_t)
    invert_direction: false         # CHECK: true if a positive joint angle turns the motor negative
    continuous_current_limit: 3.0   # A, MEASURE: the motor's continuous current (<= 10 A on the 70/10)
    output_current_limit: 6.0       # A, <= 2 x continuous
    max_following_error: 0.05       # rad: position mode only (the drive faults, 0x8611, beyond it)
    max_velocity: 3.0               # rad/s at the joint (0x607F; in current mode 0x6410:04)
    quick_stop_deceleration: 30     # rad/s^2: the quick stop's ramp (0x6085)
    heartbeat_period: 0.01          # s (0x1017)
    heartbeat_timeout: 0.05         # s: we call the drive lost after this
    master_heartbeat_timeout: 0.05  # s (0x1016): the drive faults after this without us
    status_every_n_syncs: 2         # statusword + current every 2nd SYNC: 58.6 % of the bus with
                                    # both joints (docs/hardware_canopen.md); position mode: 4
    state_transition_timeout: 0.5   # s: the longest 402 state change
    boot_timeout: 2.0               # s: the longest wait for the boot-up after NMT reset
  limits:
    angle_min: -2.0                 # rad, CHECK: inside the mechanical stops; the workspace below
    angle_max: -0.25                #   needs q1 in [-1.89, -0.39] rad
    velocity: 2.0                   # rad/s (the simulated periodic task peaks at 0.63)
    braking_deceleration: 30        # rad/s^2, <= epos2.quick_stop_deceleration
    current: 5.5                    # A, <= epos2.output_current_limit
    setpoint_rate: 2000             # A/s, MEASURE: the first control tick steps from the hold (0 A)
                                    # to the inner loop's current (0.66 A in one tick against the
                                    # emulator: 660 A/s); after it, tens of A/s (position mode:
                                    # rad/s, e.g. 2.0)
    drive_feedback_age: 0.02        # s
joint2:                     # the elbow
  epos2:
    node_id: 2                      # CHECK: this drive's DIP switches (distinct from joint 1's, not 127)
    encoder_lines: 500              # MEASURE
    gear_ratio: 50                  # MEASURE
    torque_constant: 0.0259         # MEASURE
    gear_efficiency: 0.8            # MEASURE
    invert_direction: false         # CHECK
    continuous_current_limit: 3.0   # A, MEASURE
    output_current_limit: 6.0       # A
    max_following_error: 0.05       # rad
    max_velocity: 3.0               # rad/s
    quick_stop_deceleration: 30     # rad/s^2
    heartbeat_period: 0.01
    heartbeat_timeout: 0.05
    master_heartbeat_timeout: 0.05
    status_every_n_syncs: 2
    state_transition_timeout: 0.5
    boot_timeout: 2.0
  limits:
    angle_min: 0.9                  # rad, CHECK: inside the mechanical stops and well away from
    angle_max: 2.9                  #   q2 = 0 (singular); the workspace needs q2 in [1.07, 2.74] rad
    velocity: 2.5                   # rad/s (the simulated periodic task peaks at 1.25)
    braking_deceleration: 30
    current: 5.5
    setpoint_rate: 2000             # A/s, MEASURE (as joint 1's)
    drive_feedback_age: 0.02

# ---------------------------------------------------------------- the ATI Net F/T at the hand
netft:
  address: 192.168.1.1              # CHECK: the box's address (ATI's default)
  port: 49152
  counts_per_force: 1000000         # CHECK: the box's web page ("Counts per Force", in N)
  counts_per_torque: 1000000        # CHECK: "Counts per Torque", in N m
  start_timeout: 0.5                # s: the longest wait for the first record
sensor_to_hand:                     # F_base = R(q1 + q2 + mounting_angle) [F_a, F_b], f = sign * F_base,x
  in_plane: xy                      # CHECK: the two sensor axes in the arm's plane, counter-clockwise
  mounting_angle: 0.0               # rad, CHECK: the first one's angle from the last link (elbow -> hand)
  sign: -1                          # CHECK: -1 with the handle on the sensor's tool side; the
                                    # procedure of docs/running_on_the_robot.md §9, "The sensor's
                                    # mounting and sign"
tare:
  when: disabled                    # in current mode the enabled drives' hold is 0 A: they hold
                                    # nothing, so tare before the enable, the arm at rest and
                                    # nobody touching the handle (position mode: enabled, the
                                    # drives holding the pose, as on the wrist)
  duration: 0.5                     # s
  min_samples: 100
  max_force: 5.0                    # N: a larger offset means a load on the handle
  max_torque: 0.3                   # N m
  max_spread: 1.0
  max_velocity: 0.01                # rad/s, each joint

# ---------------------------------------------------------------- the arm's own limits
workspace:                          # the hand's rectangle in the base frame [m], CHECK against
  x_min: 0.08                       # the robot's surroundings: the tasks span x = 0.10 .. 0.30 m
  x_max: 0.34                       # at y = 0 and start at (0.2, 0); x_max = 0.34 keeps q2 >= 1.07
  y_min: -0.05                      # rad, far from the stretched arm (q2 = 0 at x = 0.4)
  y_max: 0.05
limits:
  contact_force: 140                # N: ISO/TS 15066, hands and fingers, quasi-static (the default)
  sensor_age: 0.005                 # s
  deadline_misses: 3

# ---------------------------------------------------------------- real time, start, stop
realtime:
  pacing: clock
  priority: 80                      # SCHED_FIFO
  cpu: 1                            # keep the loop on one core (isolcpus=1 on the host helps)
  lock_memory: true
  require: true                     # on the robot: refuse to run without them
start:
  tolerance: 0.0175                 # rad (1 deg), current mode: put each joint there by hand,
                                    # drives disabled (a mark at the start pose on each joint helps).
                                    # The angle counts from where the drive was powered on (no
                                    # homing): power on at q = (0, 0), docs/running_on_the_robot.md
                                    # §9, "The start"
  approach_speed: 0.1               # rad/s, position mode: the move to arm.q1, arm.q2
stop:
  ramp: 0.3                         # s: Ctrl-C ramps the setpoints to hold (0 A), then disables
