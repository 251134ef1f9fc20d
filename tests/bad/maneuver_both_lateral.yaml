name: x
duration_s: 10
speed: {v0_kmh: 50}
lateral:
  path: [{start_m: 10, length_m: 50, offset_m: 3.5}]
  steering_wheel: [{duration_s: 1, to_deg: 10}]
