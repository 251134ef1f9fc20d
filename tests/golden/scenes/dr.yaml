# Golden scene (tests/test_golden.sh): the shipped dead-reckoning scene
# (scenarios/aggressive_in_lane_stop_dr.yaml) with fewer iterations: wheel
# speed, steering and the integrated yaw gyro, every odometry error term.
name: golden in-lane stop, dead reckoned
trajectory: ../../../trajectories/aggressive_in_lane_stop_10s.csv
iterations: 100
seed: 1
gravity: on
mechanism: euler
imu:
  gyro: {arw_mdps_rthz: [5, 5, 5], bis_dph: [5, 5, 5]}
  accel: {vrw_ug_rthz: [200, 200, 200], bis_ug: [50, 50, 50]}
noise: {record_s: 540, pre_period_s: 180, pink: fft}
outputs: [error_vs_time, summary]
navigation:
  mode: dead_reckoning
odometry:
  radius_error_pct: 0.5
  ticks_per_rev: 96
  steer_offset_deg: 1.0
  steer_resolution_deg: 0.1
  steer_ratio_error_pct: 1.0
  speed_from: rear
  heading_from: gyro
