trajectory: t.csv
iterations: "3000"
