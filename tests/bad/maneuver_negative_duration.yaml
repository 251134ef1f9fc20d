name: x
duration_s: -5
speed: {v0_kmh: 50}
