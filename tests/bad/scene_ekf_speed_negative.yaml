trajectory: t.csv
navigation:
  mode: ekf
ekf:
  speed_sigma_mps: -0.1
