trajectory: t.csv
navigation:
  mode: dead_reckoning
odometry:
  slip_stiffness: 4
  mu: 1
  abs_threshold: 0.9
