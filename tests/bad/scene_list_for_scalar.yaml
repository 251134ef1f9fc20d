trajectory: t.csv
iterations: [10, 20]
