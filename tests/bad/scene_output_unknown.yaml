trajectory: t.csv
outputs:
  - summary
  - budget
