trajectory: t.csv
imu:
  accel:
    vrw_ug_rthz: [200,
                  -1,
                  200]
