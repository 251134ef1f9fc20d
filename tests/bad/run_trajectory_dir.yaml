# the trajectory is a directory
trajectory: .
iterations: 2
