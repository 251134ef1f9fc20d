name: x
duration_s: 10
