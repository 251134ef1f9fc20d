trajectory: t.csv
navigation:
  mode: dead_reckoning
odometry:
  radius_error_pct: -1
