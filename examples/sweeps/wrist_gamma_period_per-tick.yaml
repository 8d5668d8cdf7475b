# The wrist's stability map (docs/stability_analysis.md, "The wrist's stability map"): the
# adaptive law's gain gamma, read per tick (theta <- theta - gamma Y f), against the controller period and the
# angle's age (timing.angle_delay: 1 = sampled at the previous SYNC, as the EPOS2's TPDO gives it),
# 30 s point-to-point runs of the experiment's configuration of forcesync paper --rig wrist (the
# corrected c_h law, a boundary layer of 0.05 N m and the projection of the k-hats):
#   forcesync sweep --config examples/sweeps/wrist_gamma_period_per-tick.yaml --out out/map_per-tick
# and the linearisation's prediction at one period (here 1 ms) and angle delay (here 1):
#   forcesync linearize --rig wrist --set run.controller=adaptive \
#     --set estimator.gamma_reading=per-tick --set estimator.c_h_law=corrected \
#     --set robust.boundary_layer=0.05 --set robust.c_h_hat_max=0.1 \
#     --set robust.k1_hat_max=0.02 --set robust.k2_hat_max=0.01 \
#     --set controller.period=0.001 --set timing.angle_delay=1 --set adaptive.gamma=0.005 \
#     --own-point --boundary adaptive.gamma --from 0.005 --to 4 --tolerance 0.005 --out out/lin
rig: wrist
name: "wrist point to point / adaptive (gamma per-tick): gamma x controller period x angle delay"
base:
  run.controller: adaptive
  estimator.gamma_reading: per-tick
  estimator.c_h_law: corrected
  robust.boundary_layer: 0.05
  robust.c_h_hat_max: 0.1
  robust.k1_hat_max: 0.02
  robust.k2_hat_max: 0.01
  run.duration: 30
  log.period: 0.01
grid:
  adaptive.gamma: {log: [0.005, 1.28], count: 49}
  controller.period: [0.0005, 0.001, 0.002]
  timing.angle_delay: [0, 1]
map: {x: adaptive.gamma, y: controller.period, stable: [converged]}
