# Stress: a 1000 deg/s roll spin for 1 s at rest, the spin axis pitched 20 deg
# and precessing at 10 deg/s (coning in the body axes), 200 Hz
# (trajectories/stress/roll_spin_1000dps_200hz.csv). Quaternion mechanism
# with its coning term. The rotation itself is integrated well; what limits
# the result is the linear interpolation of the sampled specific force,
# which rotates by Omega*h = 5 deg per sample: the chord of a rotating vector
# is shorter than its arc by (Omega*h)^2/12, so the vertical specific force
# is low by g*cos(20 deg)*(Omega*h)^2/12 = 5.85e-3 m/s^2.
# Expected (tests/test_stress.sh):
#   run:   exit 0, no NaN/Inf.
#   check: algorithmic velocity error at 1 s = 5.85e-3 m/s and position error
#          2.92e-3 m within 2 % (the closed form above, times t and t^2/2);
#          orders in [1.7, 2.4]; verdict "insufficient": this error exceeds
#          the noise 1 sigma (~2.4 mm). Rate samples at 200 Hz do not carry a
#          1000 deg/s spin to mm; an IMU that delivers increments would.
name: roll spin 1000 deg/s
trajectory: ../../trajectories/stress/roll_spin_1000dps_200hz.csv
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
