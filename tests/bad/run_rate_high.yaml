# trajectory sampled at 1 MHz
trajectory: run_rate_1mhz.csv
iterations: 2
imu: {gyro: {arw_mdps_rthz: 5}}
