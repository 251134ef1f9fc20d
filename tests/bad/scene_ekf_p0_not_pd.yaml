trajectory: t.csv
navigation:
  mode: ekf
ekf:
  p0_att_deg: 0
