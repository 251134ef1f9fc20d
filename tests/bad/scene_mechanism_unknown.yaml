trajectory: t.csv
mechanism: rk45
