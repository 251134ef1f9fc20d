# IMU columns contradicting the positions: refused at load (mc_inputs.c)
trajectory: run_imu_contradicts.csv
iterations: 2
imu: {gyro: {arw_mdps_rthz: 5}}
