trajectory: t.csv
navigation:
  mode: dead_reckoning
odometry:
  steer_ratio_error_pct: 150
