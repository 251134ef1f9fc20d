# A key that is itself a list.
trajectory: t.csv
? [iterations, seed]
: 10
