trajectory: x.csv
iterations: -5
