name: no trajectory value
trajectory:
iterations: 10
