# Golden scene (tests/test_golden.sh): the EKF of the shipped scene
# (scenarios/aggressive_in_lane_stop_ekf.yaml: wheel speed and the
# non-holonomic constraints) on the rotated lane change and stop
# (tests/golden/rotated_lane_change_7s.csv: road heading 37°, a lane change
# while braking), so that a mix-up of north/east with along/cross shows.
# Few iterations: the budget runs one Monte Carlo per source.
name: golden rotated lane change, EKF-aided
trajectory: ../rotated_lane_change_7s.csv
iterations: 40
seed: 3
gravity: on
mechanism: euler
imu:
  gyro: {arw_mdps_rthz: [5, 5, 5], bis_dph: [5, 5, 5]}
  accel: {vrw_ug_rthz: [200, 200, 200], bis_ug: [50, 50, 50]}
noise: {record_s: 540, pre_period_s: 180, pink: fft}
outputs: [error_vs_time, summary]
navigation:
  mode: ekf
odometry:
  radius_error_pct: 0.5
  ticks_per_rev: 96
  steer_offset_deg: 1.0
  steer_resolution_deg: 0.1
  steer_ratio_error_pct: 1.0
  speed_from: rear
  heading_from: gyro
