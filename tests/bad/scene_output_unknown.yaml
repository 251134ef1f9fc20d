trajectory: t.csv
outputs:
  - summary
  - histogram
