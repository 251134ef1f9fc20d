trajectory: t.csv
name: {first: a, second: b}
