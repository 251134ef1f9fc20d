# Stress: a one-hour free-inertial run at rest with the seed's MEMS noise
# (trajectories/stress/rest_1h_1hz.csv: 1 Hz, since rest is integrated
# exactly at any rate and a 1 Hz file stays at 3601 short rows). The noise
# record must hold the pre-period and the hour. Over an hour the tilt grows
# to ~0.4 rad (3 sigma) and the position error to thousands of km on a flat
# non-rotating Earth: far beyond the small-angle regime of the closed forms.
# Expected (tests/test_stress.sh):
#   run:   exit 0, every output value finite; stdout flags "closed forms out
#          of their validity" (3 sigma tilt > 0.1 rad).
#   check: algorithmic position error < 1 nm (rest), flagged likewise.
name: one-hour free-inertial run
trajectory: ../../trajectories/stress/rest_1h_1hz.csv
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
noise:
  record_s: 3800
  pre_period_s: 180
outputs: [error_vs_time, summary]
