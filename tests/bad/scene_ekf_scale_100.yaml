trajectory: t.csv
navigation:
  mode: ekf
ekf:
  scale_sigma_pct: 100
