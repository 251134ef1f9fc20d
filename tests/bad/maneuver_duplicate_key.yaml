name: x
duration_s: 10
duration_s: 12
speed: {v0_kmh: 50}
