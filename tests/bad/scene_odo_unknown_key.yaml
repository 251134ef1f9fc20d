trajectory: t.csv
navigation:
  mode: dead_reckoning
odometry:
  wheel_radius: 0.3
