# Stress: a vertical loop through 90 deg, Euler mechanism told to stop at its
# singularity. 20 m/s, pitch rate 1 rad/s (radius 20 m), pitch 0 -> 183 deg
# in 3.2 s (trajectories/stress/loop_20mps_100hz.csv, 100 Hz).
# Expected (tests/test_stress.sh):
#   run:   exit 1, nothing written, stderr names the time and the angle:
#          "Euler mechanism singular at t = 1.56 s: pitch 89.3... deg".
#   check: exit 1, "verdict: refused: ... singular at t = 1.56 s".
name: loop through 90 deg (euler, stop)
trajectory: ../../trajectories/stress/loop_20mps_100hz.csv
iterations: 1000
seed: 1
gravity: on
mechanism: euler
euler_singularity: stop
# Sensor noise of seed Table 2.2 on all axes (scenarios/README.md for keys and units).
imu:
  gyro:
    arw_mdps_rthz: [5, 5, 5]
    bis_dph: [5, 5, 5]
  accel:
    vrw_ug_rthz: [200, 200, 200]
    bis_ug: [50, 50, 50]
outputs: [error_vs_time, summary]
