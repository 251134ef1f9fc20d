name: x
duration_s: 10
speed: {v0_kmh: 50}
lateral:
  path: [{start_m: 10, offset_m: 3.5}]
