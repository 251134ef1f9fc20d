trajectory: t.csv
navigation:
  mode: dead_reckoning
ekf:
  nhc_sigma_mps: 0.1
