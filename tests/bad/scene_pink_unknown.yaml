trajectory: t.csv
noise: {pink: ar1}
