# Stress: lateral vibration of 2 g at 50 Hz = a quarter of the 200 Hz sample
# rate, at rest (trajectories/stress/vibration_50hz_2g_200hz.csv). The
# samples of a(t) = A sin(2 pi f t) at fs/4 are 0, A, 0, -A: integrated as
# a linear interpolant they advance the position by 2 h^2 A per period
# instead of the true 8 h^2 A/pi, so the position drifts by
# (8/pi - 2) h^2 A per period: 26.8 mm over 2 s (100 periods).
# Expected (tests/test_stress.sh):
#   run:   exit 0, no NaN/Inf.
#   check: algorithmic position error at the end = (8/pi - 2) h^2 A * 100
#          = 0.02680 m within 1 %; verdict "insufficient" and "NOT in the
#          second-order regime" (at 2h the vibration sits at Nyquist).
name: vibration at fs/4 with 2 g
trajectory: ../../trajectories/stress/vibration_50hz_2g_200hz.csv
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
