trajectory: t.csv
imu:
  gyro:
    arw_mdps_rthz: 5
    arw_dph: 5
