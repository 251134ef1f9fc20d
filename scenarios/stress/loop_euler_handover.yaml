# Stress: the vertical loop of loop_euler_stop.yaml, Euler mechanism allowed
# to hand over to the quaternion mechanism at its singularity.
# Expected (tests/test_stress.sh):
#   run:   exit 0, no NaN/Inf; stdout "euler mechanism handed over to
#          quaternion in N of N iterations (first at t = 1.56 s)"; 1 sigma per
#          axis within 1 % of loop_quaternion.yaml (measured 3e-4: the Euler
#          steps just below 90 deg integrate noisy rates amplified ~100-fold).
#   check: "handed over to quaternion at t = 1.56 s"; algorithmic position
#          error equal to loop_quaternion.yaml's within 1 um (0.419 mm).
name: loop through 90 deg (euler, hand-over)
trajectory: ../../trajectories/stress/loop_20mps_100hz.csv
iterations: 1000
seed: 1
gravity: on
mechanism: euler
euler_singularity: handover
# Sensor noise of seed Table 2.2 on all axes (scenarios/README.md for keys and units).
imu:
  gyro:
    arw_mdps_rthz: [5, 5, 5]
    bis_dph: [5, 5, 5]
  accel:
    vrw_ug_rthz: [200, 200, 200]
    bis_ug: [50, 50, 50]
outputs: [error_vs_time, summary]
