trajectory: t.csv
noise:
  record_s: long
