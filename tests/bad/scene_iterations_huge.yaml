trajectory: t.csv
iterations: 1000000001
