trajectory: t.csv
noise:
  record_s: 0
