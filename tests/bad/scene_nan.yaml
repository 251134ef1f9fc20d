trajectory: t.csv
imu:
  gyro: {bis_dph: [5, .nan, 5]}
