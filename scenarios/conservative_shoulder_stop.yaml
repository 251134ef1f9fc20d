# The seed's first scenario (§2.2.3): at 100 km/h every exteroceptive sensor is lost;
# the car brakes moderately to a standstill at t = 20 s and changes one lane
# width to the right onto the hard shoulder early in the stop, on inertial data
# alone.
# Seed noise levels (Table 2.2), as the in-lane stop. Keys, units and
# defaults: scenarios/README.md. Trajectory and maneuver: trajectories/README.md.
name: conservative shoulder stop
# Relative to this file's directory. Written by traj_make (trajectories/)
# from trajectories/maneuvers/conservative_shoulder_stop.yaml.
trajectory: ../trajectories/conservative_shoulder_stop_20s.csv
# 3000 iterations as the seed (§2.2.3): 1σ to 1.3 % (relative standard error).
iterations: 3000
seed: 1
gravity: on
mechanism: euler
imu:
  gyro:
    arw_mdps_rthz: [5, 5, 5]   # angle random walk, mdps/√Hz
    bis_dph: [5, 5, 5]         # bias instability, °/h
  accel:
    vrw_ug_rthz: [200, 200, 200]  # velocity random walk, µg/√Hz
    bis_ug: [50, 50, 50]          # bias instability, µg
noise:
  record_s: 540
  pre_period_s: 180
  pink: fft
outputs: [error_vs_time, summary, samples]
