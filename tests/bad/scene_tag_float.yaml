# !!float on an integer key: refused, a tag never overrules the key type.
trajectory: t.csv
iterations: !!float 60
