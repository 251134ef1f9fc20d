trajectory: t.csv
imu:
  gyro:
    arw_mdps_rthz: {x: 5, y: 5, z: 5}
