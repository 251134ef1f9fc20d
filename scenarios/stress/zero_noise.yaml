# Stress: the in-lane stop without any noise.
# Expected (tests/test_stress.sh):
#   run:   exit 0; 1 sigma 0 on every axis; the mean error at the end equals
#          the algorithmic error `strapsim check` reports (N, E, D) to 1e-15 m
#          (the same mechanism on the same samples: the same bits).
name: in-lane stop without noise
trajectory: ../../trajectories/aggressive_in_lane_stop_10s.csv
iterations: 20
seed: 1
gravity: on
mechanism: euler
outputs: [error_vs_time, summary]
