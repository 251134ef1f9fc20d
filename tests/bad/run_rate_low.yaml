# trajectory sampled at 0.01 Hz
trajectory: run_rate_0p01hz.csv
iterations: 2
imu: {gyro: {arw_mdps_rthz: 5}}
