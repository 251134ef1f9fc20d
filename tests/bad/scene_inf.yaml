trajectory: t.csv
noise:
  record_s: inf
