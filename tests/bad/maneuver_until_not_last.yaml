name: x
duration_s: 10
speed:
  v0_kmh: 50
  segments:
    - {duration_s: 0.5, to_mps2: -3, until: stop}
    - {duration_s: 1, to_mps2: 0}
