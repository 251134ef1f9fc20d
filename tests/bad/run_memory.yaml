# a 1/f record of 1e6 s at 100 kHz: 1e11 samples, 2 TB per thread
trajectory: run_rate_100khz.csv
iterations: 2
imu: {gyro: {bis_dph: 5}}
noise: {record_s: 1000000}
