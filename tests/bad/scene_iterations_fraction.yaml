trajectory: t.csv
iterations: 2.5
