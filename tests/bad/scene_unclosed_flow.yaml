trajectory: x.csv
imu:
  gyro: {arw_mdps_rthz: [5, 5
