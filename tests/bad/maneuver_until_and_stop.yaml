name: x
duration_s: 20
speed:
  v0_kmh: 50
  segments:
    - {duration_s: 0.5, to_mps2: -3, until: stop}
  stop: {at_s: 15}
