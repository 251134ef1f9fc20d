trajectory: t.csv
iteration: 10
