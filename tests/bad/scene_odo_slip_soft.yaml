trajectory: t.csv
navigation:
  mode: dead_reckoning
odometry:
  slip_stiffness: 2
  mu: 1
