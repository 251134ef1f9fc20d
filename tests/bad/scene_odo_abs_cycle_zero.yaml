trajectory: t.csv
navigation:
  mode: dead_reckoning
odometry:
  abs_cycle_hz: 0
