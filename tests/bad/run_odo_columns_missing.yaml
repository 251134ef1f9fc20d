# a dead-reckoning scene on a trajectory of 19 columns (no odometry columns)
name: odometry columns missing
trajectory: ../../trajectories/stress/in_lane_stop_10hz.csv
iterations: 2
navigation:
  mode: dead_reckoning
