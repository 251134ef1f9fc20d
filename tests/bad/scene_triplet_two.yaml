trajectory: t.csv
imu:
  accel:
    bis_ug: [50, 50]
