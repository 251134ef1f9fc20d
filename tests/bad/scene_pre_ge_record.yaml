trajectory: t.csv
noise:
  record_s: 180
  pre_period_s: 180
