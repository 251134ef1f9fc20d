# t_s in milliseconds: refused as 0.2 Hz with a hint, not blamed on the noise record
trajectory: run_ms_timestamps.csv
iterations: 2
imu: {gyro: {arw_mdps_rthz: 5}}
