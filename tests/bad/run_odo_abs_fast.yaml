# an ABS cycle too fast for the trajectory's 100 Hz: fewer than ten samples per cycle
name: ABS cycle above a tenth of the sample rate
trajectory: odo_rest_100hz.csv
iterations: 2
navigation:
  mode: dead_reckoning
odometry:
  abs_threshold: 0.5
  abs_cycle_hz: 12
