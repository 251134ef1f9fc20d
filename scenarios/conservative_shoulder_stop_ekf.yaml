# conservative shoulder stop (scenarios/conservative_shoulder_stop.yaml, the seed's IMU), navigated
# as a car would without its exteroceptive sensors: 2-D dead reckoning from
# the rear wheel speed and the integrated yaw gyro (doc/odometry.md). Keys,
# units and defaults: scenarios/README.md.
name: conservative shoulder stop, EKF-aided (wheel speed and NHC)
# Relative to this file's directory. Written by traj_make (trajectories/)
# from trajectories/maneuvers/conservative_shoulder_stop.yaml.
trajectory: ../trajectories/conservative_shoulder_stop_20s.csv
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
navigation:
  mode: ekf
# Wheel-speed and steering sensors of a production car (doc/odometry.md
# "Parameters"): ABS tone wheel of 48 teeth counted on both edges, an
# uncalibrated effective radius (tyre pressure, wear, load: 0.5 % 1σ), the
# brush tyre model's braking slip (defaults), a steering-angle sensor with
# 0.1° resolution.
odometry:
  radius_error_pct: 0.5
  ticks_per_rev: 96
  steer_offset_deg: 1.0
  steer_resolution_deg: 0.1
  steer_ratio_error_pct: 1.0
  speed_from: rear
  heading_from: gyro
