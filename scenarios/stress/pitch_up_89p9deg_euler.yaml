# Stress: pitch up to 89.9 deg, Euler mechanism. At rest, the pitch rises
# along a raised cosine from 0 to 89.9 deg in 2 s and is held for 1 s
# (trajectories/stress/pitch_up_89p9deg_200hz.csv, 200 Hz, traj_make_stress).
# |cos 89.9 deg| = 1.75e-3 stays above the refusal bound 1e-3: the Euler
# angles' 1/cos(pitch) = 573 amplifies the rates, but the mechanism does not
# stop. Expected (tests/test_stress.sh):
#   run:   exit 0, no NaN/Inf in the outputs; 1 sigma per axis within 0.1 %
#          of pitch_up_89p9deg_quaternion.yaml (same seed and iterations).
#   check: algorithmic position error at the end < 0.5 mm (measured 0.207 mm),
#          observed orders in [1.7, 2.4]; the same as the quaternion scene's.
name: pitch up to 89.9 deg (euler)
trajectory: ../../trajectories/stress/pitch_up_89p9deg_200hz.csv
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
