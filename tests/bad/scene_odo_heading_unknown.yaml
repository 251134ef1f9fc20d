trajectory: t.csv
navigation:
  mode: dead_reckoning
odometry:
  heading_from: compass
