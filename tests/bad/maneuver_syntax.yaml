name: x
duration_s: 10
speed: {v0_kmh: 50
