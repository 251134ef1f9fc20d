trajectory: t.csv
navigation:
  mode: ekf
ekf:
  nhc_sigma_mps: 0
