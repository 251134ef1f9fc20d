trajectory: t.csv
navigation:
  mode: kalman
