trajectory: t.csv
navigation:
  mode: ekf
