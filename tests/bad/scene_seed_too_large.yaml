trajectory: t.csv
# 2^64: one more than the largest seed.
seed: 18446744073709551616
