# Stress: pitch up to 89.9 deg, quaternion mechanism (the reference for
# pitch_up_89p9deg_euler.yaml; same trajectory, noise and seed).
# Expected (tests/test_stress.sh):
#   run:   exit 0, no NaN/Inf; 1 sigma per axis within 0.1 % of the Euler scene.
#   check: algorithmic position error at the end < 0.5 mm, orders in [1.7, 2.4].
name: pitch up to 89.9 deg (quaternion)
trajectory: ../../trajectories/stress/pitch_up_89p9deg_200hz.csv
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
