# trajectory sampled at 1e300 Hz: the noise record would have 5e302 samples
trajectory: run_rate_1e300hz.csv
iterations: 2
imu: {gyro: {arw_mdps_rthz: 5}}
