# Stress: the seed's in-lane stop sampled at 10 Hz
# (trajectories/stress/in_lane_stop_10hz.csv) with the seed's noise.
# Expected (tests/test_stress.sh):
#   run:   exit 0, no NaN/Inf.
#   check: algorithmic position error at the end 0.168 m (within 5 %), of
#          the order of the noise 1 sigma; verdict "insufficient" and "NOT in
#          the second-order regime" (the 0.5 s onset is 5 samples).
name: in-lane stop at 10 Hz
trajectory: ../../trajectories/stress/in_lane_stop_10hz.csv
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
