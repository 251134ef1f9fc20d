# A flow list that is never closed.
trajectory: t.csv
imu:
  gyro:
    arw_mdps_rthz: [5, 5, 5
    bis_dph: 5
