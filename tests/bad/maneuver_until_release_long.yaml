name: x
duration_s: 10
speed:
  v0_kmh: 20
  segments:
    - {duration_s: 0.5, to_mps2: -6, until: stop, release_s: 3}
