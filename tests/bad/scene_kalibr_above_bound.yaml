# imu.kalibr: a density above the physical bound of the noise kind it sets.
trajectory: ../../trajectories/aggressive_in_lane_stop_10s.csv
imu:
  kalibr: imu_kalibr_huge.yaml
