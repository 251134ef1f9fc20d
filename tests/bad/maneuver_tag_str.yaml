name: x
duration_s: !!str 10
speed: {v0_kmh: 50}
