# Stress: the in-lane stop with the seed's noise times 100 (3 sigma tilt
# 0.14 rad after 10 s: past the small-angle regime).
# Expected (tests/test_stress.sh, same seed and iterations as noise_x1.yaml):
#   run:   exit 0, no NaN/Inf; stdout flags "closed forms out of their
#          validity"; 1 sigma per axis = 100 x noise_x1's within 3 % (the
#          error is no longer linear in the noise: measured 0.3 to 1.2 %).
name: in-lane stop, seed noise x100
trajectory: ../../trajectories/aggressive_in_lane_stop_10s.csv
iterations: 1000
seed: 1
gravity: on
mechanism: euler
# The seed's Table 2.2 noise times 100.
imu:
  gyro:
    arw_mdps_rthz: 500
    bis_dph: 500
  accel:
    vrw_ug_rthz: 20000
    bis_ug: 5000
outputs: [error_vs_time, summary]
