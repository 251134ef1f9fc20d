trajectory: t.csv
initial:
  covariance_file: initial_nul_byte.csv
