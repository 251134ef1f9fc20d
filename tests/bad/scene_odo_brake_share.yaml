trajectory: t.csv
navigation:
  mode: dead_reckoning
odometry:
  brake_front: 1.5
