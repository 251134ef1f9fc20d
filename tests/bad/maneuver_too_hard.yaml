name: x
duration_s: 10
speed: {v0_kmh: 120}
lateral:
  steering_wheel: [{duration_s: 2, to_deg: 700}]
