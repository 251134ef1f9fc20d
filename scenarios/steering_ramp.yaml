# Increasing steering at a constant 80 km/h up to about 0.5 g lateral
# acceleration: heading changes by about 80° in 12 s, so the error turns with
# the car.
# Seed noise levels (Table 2.2), as the in-lane stop. Keys, units and
# defaults: scenarios/README.md. Trajectory and maneuver: trajectories/README.md.
name: steering ramp at 80 km/h
# Relative to this file's directory. Written by traj_make (trajectories/)
# from trajectories/maneuvers/steering_ramp.yaml.
trajectory: ../trajectories/steering_ramp_80kmh.csv
# 3000 iterations as the seed (§2.2.3): 1σ to 1.3 % (relative standard error).
iterations: 3000
seed: 1
gravity: on
mechanism: euler
imu:
  gyro:
    arw_mdps_rthz: [5, 5, 5]   # angle random walk, mdps/√Hz
    bis_dph: [5, 5, 5]         # bias instability, °/h
  accel:
    vrw_ug_rthz: [200, 200, 200]  # velocity random walk, µg/√Hz
    bis_ug: [50, 50, 50]          # bias instability, µg
noise:
  record_s: 540
  pre_period_s: 180
  pink: fft
outputs: [error_vs_time, summary]
