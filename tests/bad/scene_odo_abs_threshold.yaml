trajectory: t.csv
navigation:
  mode: dead_reckoning
odometry:
  abs_threshold: 1.5
