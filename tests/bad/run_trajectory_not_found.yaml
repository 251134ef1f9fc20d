# the trajectory file does not exist
trajectory: no_such_trajectory.csv
iterations: 2
