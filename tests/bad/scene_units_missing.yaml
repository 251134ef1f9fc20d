# a noise density without its unit in the key
trajectory: x.csv
imu:
  gyro: {arw: 5}
