# Stress reference: the in-lane stop with the seed's noise (as the default
# scene), the baseline of noise_x1e-6.yaml and noise_x100.yaml.
# Expected (tests/test_stress.sh): run exit 0, no NaN/Inf.
name: in-lane stop, seed noise x1
trajectory: ../../trajectories/aggressive_in_lane_stop_10s.csv
iterations: 1000
seed: 1
gravity: on
mechanism: euler
# The seed's Table 2.2 noise times 1.
imu:
  gyro:
    arw_mdps_rthz: 5
    bis_dph: 5
  accel:
    vrw_ug_rthz: 200
    bis_ug: 50
outputs: [error_vs_time, summary]
