# record 185 s - pre-period 180 s leaves 5 s for a 10 s trajectory
trajectory: ../../trajectories/aggressive_in_lane_stop_10s.csv
iterations: 2
imu: {gyro: {arw_mdps_rthz: 5}}
noise: {record_s: 185}
