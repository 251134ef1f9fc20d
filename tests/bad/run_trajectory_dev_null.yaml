# the trajectory is an empty device
trajectory: /dev/null
iterations: 2
