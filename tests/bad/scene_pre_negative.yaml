trajectory: t.csv
noise:
  record_s: 540
  pre_period_s: -1
