trajectory: t.csv
imu:
