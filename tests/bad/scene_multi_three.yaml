name: three problems
trajectory: ../../trajectories/aggressive_in_lane_stop_10s.csv
iteration: 3000
seed: 1
imu:
  gyro: {arw_mdps_rthz: [5, 5, 5], bis_dph: [5, -5, 5]}
  accel: {vrw_ug_rthz: 200}
noise: {record_s: 540, pre_period_s: 180, pink: pinkish}
