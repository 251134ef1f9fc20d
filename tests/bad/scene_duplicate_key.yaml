trajectory: t.csv
seed: 1
iterations: 10
seed: 2
