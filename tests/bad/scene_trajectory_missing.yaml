name: no trajectory key
iterations: 10
