trajectory: t.csv
odometry:
  radius_error_pct: 0.5
