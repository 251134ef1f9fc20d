trajectory: t.csv
seed: -1
