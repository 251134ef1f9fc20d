trajectory: t.csv
initial:
  covariance_file: initial_cr_only.csv
