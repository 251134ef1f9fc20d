# Stress: a 2 s urban stop from 30 km/h sampled at 10 kHz with the seed's
# noise. The trajectory (20 001 rows, 3.5 MB) is not shipped: write it with
#   build/trajectories/traj_make_stress --all trajectories/stress/
# Each iteration draws 9 min records of 5.4 million samples per axis.
# Expected (tests/test_stress.sh, 2 iterations: enough to see that the
# per-sample noise sigma Q*sqrt(fs) and the 5.4 M-point records stay finite
# and correct in shape; the statistics are tested at 200 Hz):
#   run:   exit 0, no NaN/Inf.
#   check: algorithmic position error < 1e-7 m, orders in [1.7, 2.4].
name: urban stop at 10 kHz
trajectory: ../../trajectories/stress/urban_stop_2s_10khz.csv
iterations: 1000
seed: 1
gravity: on
mechanism: euler
# Sensor noise of seed Table 2.2 on all axes (scenarios/README.md for keys and units).
imu:
  gyro:
    arw_mdps_rthz: [5, 5, 5]
    bis_dph: [5, 5, 5]
  accel:
    vrw_ug_rthz: [200, 200, 200]
    bis_ug: [50, 50, 50]
outputs: [error_vs_time, summary]
