trajectory: t.csv
iterations: 0
