trajectory: t.csv
imu:
  gyro:
    gm_tau_s: [30, 0, 30]
    gm_bias_dph: [0, 5, 0]
