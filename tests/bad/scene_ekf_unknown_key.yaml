trajectory: t.csv
navigation:
  mode: ekf
ekf:
  q_gyro: 1
