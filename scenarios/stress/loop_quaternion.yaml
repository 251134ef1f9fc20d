# Stress: the vertical loop of loop_euler_stop.yaml, quaternion mechanism
# (no singularity).
# Expected (tests/test_stress.sh):
#   run:   exit 0, no NaN/Inf.
#   check: algorithmic position error at the end < 1 mm (measured 0.419 mm),
#          observed orders in [1.7, 2.4].
name: loop through 90 deg (quaternion)
trajectory: ../../trajectories/stress/loop_20mps_100hz.csv
iterations: 1000
seed: 1
gravity: on
mechanism: quaternion
# Sensor noise of seed Table 2.2 on all axes (scenarios/README.md for keys and units).
imu:
  gyro:
    arw_mdps_rthz: [5, 5, 5]
    bis_dph: [5, 5, 5]
  accel:
    vrw_ug_rthz: [200, 200, 200]
    bis_ug: [50, 50, 50]
outputs: [error_vs_time, summary]
