# !!str makes 60 text: refused as the quoted '60' is (scenarios/README.md, numbers).
trajectory: t.csv
iterations: !!str 60
