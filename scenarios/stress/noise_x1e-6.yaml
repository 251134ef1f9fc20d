# Stress: the in-lane stop with the seed's noise times 1e-6 (errors of
# 0.1 um against positions of 180 m: 1e7 ulp, no precision loss).
# Expected (tests/test_stress.sh, same seed and iterations as noise_x1.yaml):
#   run:   exit 0, no NaN/Inf; 1 sigma per axis = 1e-6 x noise_x1's within
#          1 % (linearity over six decades; measured 1e-4).
#   check: verdict "insufficient": the algorithmic error (2.6 um) is now 13x
#          the noise 1 sigma.
name: in-lane stop, seed noise x1e-6
trajectory: ../../trajectories/aggressive_in_lane_stop_10s.csv
iterations: 1000
seed: 1
gravity: on
mechanism: euler
# The seed's Table 2.2 noise times 1e-06.
imu:
  gyro:
    arw_mdps_rthz: 5e-06
    bis_dph: 5e-06
  accel:
    vrw_ug_rthz: 0.0002
    bis_ug: 5e-05
outputs: [error_vs_time, summary]
