# aggressive in-lane stop (scenarios/aggressive_in_lane_stop.yaml, the seed's IMU), navigated
# as a car would without its exteroceptive sensors: 2-D dead reckoning from
# the rear wheel speed and the integrated yaw gyro (doc/odometry.md). Keys,
# units and defaults: scenarios/README.md.
name: aggressive in-lane stop, EKF-aided (wheel speed and NHC)
# Relative to this file's directory. Written by traj_make (trajectories/).
trajectory: ../trajectories/aggressive_in_lane_stop_10s.csv
# The seed runs 3000 iterations per scenario (§2.2.3); the 1σ estimate then
# has a relative standard error of about 1/sqrt(2·3000) = 1.3 %.
iterations: 3000
seed: 1
gravity: on
mechanism: euler
# Sensor noise, seed Table 2.2 (realistic MEMS performance), per body axis
# [x, y, z]. Bias instability is given as the Allan-deviation floor σ_BIS.
imu:
  gyro:
    arw_mdps_rthz: [5, 5, 5]   # angle random walk, mdps/√Hz
    bis_dph: [5, 5, 5]         # bias instability, °/h
  accel:
    vrw_ug_rthz: [200, 200, 200]  # velocity random walk, µg/√Hz
    bis_ug: [50, 50, 50]          # bias instability, µg
# Each iteration draws a 9 min record per axis; the mean of the 3 min before
# the navigation window is subtracted (offset estimated at rest, seed §2.2.2).
# 1/f noise is shaped in the frequency domain (FFT), as the seed does.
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
