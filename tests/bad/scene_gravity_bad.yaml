trajectory: t.csv
gravity: maybe
