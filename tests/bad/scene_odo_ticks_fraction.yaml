trajectory: t.csv
navigation:
  mode: dead_reckoning
odometry:
  ticks_per_rev: 48.5
