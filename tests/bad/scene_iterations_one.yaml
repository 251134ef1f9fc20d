trajectory: t.csv
iterations: 1
