name: x
duration_s: 10
speed:
  v0_kmh: 50
  segments:
    - {duration_s: 0.5, to_mps2: -3, release_s: 1}
