# Golden scene (tests/test_golden.sh): free inertial on the rotated lane
# change and stop (tests/golden/rotated_lane_change_7s.csv: road heading
# 37°, heading changing through the lane change), where every other
# free-inertial golden scene starts heading north: the along/cross columns
# are not the north/east ones here.
name: golden rotated lane change
trajectory: ../rotated_lane_change_7s.csv
iterations: 100
seed: 5
gravity: on
mechanism: euler
imu:
  gyro: {arw_mdps_rthz: [5, 5, 5], bis_dph: [5, 5, 5]}
  accel: {vrw_ug_rthz: [200, 200, 200], bis_ug: [50, 50, 50]}
noise: {record_s: 540, pre_period_s: 180, pink: fft}
outputs: [error_vs_time, summary]
