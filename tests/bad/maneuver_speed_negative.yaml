name: x
duration_s: 10
speed:
  v0_kmh: 36
  segments:
    - {duration_s: 1, to_mps2: -3}
    - {duration_s: 9, to_mps2: -3}
